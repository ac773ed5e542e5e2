#include "candela/app/output_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "candela/core/error.h"

namespace candela::app {

namespace fs = std::filesystem;

void prepare_output(const fs::path& path, bool force, const std::string& what) {
    const std::string name = path.string();
    struct stat st {};
    if (::stat(name.c_str(), &st) == 0) {
        if (S_ISDIR(st.st_mode))
            throw Error(name + ": is a folder; the " + what + " needs a file name (e.g. " +
                        (path / ("out" + path.extension().string())).string() + ")");
        if (!S_ISREG(st.st_mode))
            throw Error(name + ": not a regular file; refusing to replace it with the " + what);
        const bool no_write_bit = (st.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) == 0;
        if (!force && (no_write_bit || ::access(name.c_str(), W_OK) != 0))
            throw Error(name +
                        ": the file is read-only; refusing to replace it (--force "
                        "replaces it, keeping its mode)");
        return;
    }
    const fs::path folder = path.parent_path();
    if (folder.empty()) return;
    std::error_code ec;
    if (fs::is_directory(folder, ec)) return;
    if (fs::exists(folder, ec)) throw Error(name + ": " + folder.string() + " is not a folder");
    fs::create_directories(folder, ec);
    if (ec)
        throw Error(name + ": cannot create the folder " + folder.string() + ": " + ec.message());
}

void write_atomically(const fs::path& path,
                      const std::function<void(const std::string& tmp)>& write) {
    fs::path tmp = path;
    tmp += ".partial" + path.extension().string();
    const std::string name = path.string(), tmp_name = tmp.string();
    try {
        write(tmp_name);
    } catch (...) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw;
    }
    struct stat old {};
    if (::stat(name.c_str(), &old) == 0 && S_ISREG(old.st_mode)) {
        // The replacement keeps the file's mode, and its owner where we may set it.
        ::chmod(tmp_name.c_str(), old.st_mode & 07777);
        struct stat now {};
        if (::stat(tmp_name.c_str(), &now) == 0 &&
            (now.st_uid != old.st_uid || now.st_gid != old.st_gid) &&
            ::chown(tmp_name.c_str(), old.st_uid, old.st_gid) != 0)
            warn(name + ": was owned by uid " + std::to_string(old.st_uid) + ", gid " +
                 std::to_string(old.st_gid) + "; the new file is owned by uid " +
                 std::to_string(now.st_uid) + ", gid " + std::to_string(now.st_gid) + " (" +
                 std::strerror(errno) + ")");
    }
    if (std::rename(tmp_name.c_str(), name.c_str()) != 0) {
        const int err = errno;  // before remove() can change it
        std::error_code ec;
        fs::remove(tmp, ec);
        throw Error(name + ": cannot write: " + std::strerror(err));
    }
}

std::vector<uint8_t> read_bytes(const fs::path& path) {
    const std::string name = path.string();
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(name + ": not found");
    if (!fs::is_regular_file(path, ec)) throw Error(name + ": not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(name + ": cannot read: " + std::strerror(errno));
    std::vector<uint8_t> out((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
    if (in.bad()) throw Error(name + ": cannot read: " + std::strerror(errno));
    return out;
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) throw Error(path + ": cannot write: " + std::strerror(errno));
    const size_t n = std::fwrite(bytes.data(), 1, bytes.size(), f);
    // On disk before the rename makes it the checkpoint: a machine that goes down right after
    // still has a whole file.
    const bool synced = n == bytes.size() && std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
    const int err = errno;
    if (std::fclose(f) != 0 || !synced)
        throw Error(path + ": cannot write: " + std::strerror(!synced ? err : errno));
}

}  // namespace candela::app
