#include "candela/io/files.h"

#include <cstdint>
#include <filesystem>
#include <fstream>

#include "candela/core/error.h"

namespace candela::io {

namespace fs = std::filesystem;

std::string file_problem(const std::string& path) {
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);  // follows symbolic links
    switch (st.type()) {
        case fs::file_type::regular:
            return "";
        case fs::file_type::directory:
            return "is not a regular file (a directory)";
        case fs::file_type::character:
            return "is not a regular file (a character device)";
        case fs::file_type::block:
            return "is not a regular file (a block device)";
        case fs::file_type::fifo:
            return "is not a regular file (a FIFO)";
        case fs::file_type::socket:
            return "is not a regular file (a socket)";
        case fs::file_type::not_found:
            return "not found";
        default:
            return ec ? "cannot be accessed (" + ec.message() + ")" : "is not a regular file";
    }
}

namespace {

template <class Bytes>
Bytes read_whole(const std::string& path, const std::string& what) {
    if (std::string p = file_problem(path); !p.empty()) throw Error(path, 0, 0, what + " " + p);
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(path, ec);
    std::ifstream in(path, std::ios::binary);
    if (ec || !in) throw Error(path, 0, 0, "cannot open " + what);
    Bytes bytes(static_cast<size_t>(size), '\0');
    if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size)))
        throw Error(path, 0, 0, "cannot read " + what);
    return bytes;
}

}  // namespace

std::vector<unsigned char> read_file_bytes(const std::string& path, const std::string& what) {
    return read_whole<std::vector<unsigned char>>(path, what);
}

std::string read_file_text(const std::string& path, const std::string& what) {
    return read_whole<std::string>(path, what);
}

}  // namespace candela::io
