#include "fuzz_support.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "candela/io/image.h"

namespace candela::fuzz {

namespace fs = std::filesystem;

namespace {

void remove_scratch() {
    std::error_code ec;
    fs::remove_all(scratch_dir(), ec);
}

}  // namespace

const std::string& scratch_dir() {
    // Never destroyed: remove_scratch runs at exit, after static destructors would have run.
    static const std::string* dir = [] {
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/candela-fuzz-XXXXXX";
        if (!mkdtemp(pattern.data())) std::abort();
        auto* path = new std::string(pattern);
        std::atexit(remove_scratch);
        return path;
    }();
    return *dir;
}

std::string write_scratch(const std::string& name, std::string_view bytes) {
    std::string path = scratch_dir() + "/" + name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    out.close();
    if (!out) std::abort();  // the harness, not the loader, failed
    return path;
}

void use_fuzz_image_budget() {
    static const bool set = [] {
        io::set_max_image_pixels(uint64_t(1) << 22);
        return true;
    }();
    (void)set;
}

}  // namespace candela::fuzz
