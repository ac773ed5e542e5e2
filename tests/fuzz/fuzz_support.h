// Shared by the libFuzzer targets (tests/fuzz/README.md): the loaders read files by path, so each
// target writes its input to a file in a private temporary folder and hands the loader that path.
// A loader may reject any input by throwing candela::Error; every other outcome — a crash, a
// sanitizer report, another exception escaping, a hang or an allocation past -rss_limit_mb —
// is a finding, and libFuzzer stops on it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "candela/core/error.h"

namespace candela::fuzz {

// The folder (created on first use, removed at exit) that holds this process's input files.
// Nothing else is in it, so relative paths in an input (an OBJ's mtllib, a glTF's buffer uri,
// a scene's mesh) resolve to files that do not exist, or to the input's own parts.
const std::string& scratch_dir();

// Writes `bytes` to scratch_dir()/name and returns the path.
std::string write_scratch(const std::string& name, std::string_view bytes);

// The pixel budget of the targets that decode images (io/image.h): 2^22 pixels (2048 × 2048),
// not the library's 2^28. An image at the library's limit (a 25-byte TGA declaring 16384 × 16384,
// regression F4) is a legitimate 1 GiB decode that takes over 10 s under ASan: a libFuzzer
// timeout, not a defect. The budget check itself is what the targets exercise.
void use_fuzz_image_budget();

inline std::string_view as_view(const uint8_t* data, size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

// Runs `load`; candela::Error is the loaders' one accepted way to say no.
template <class F>
void expect_loaded_or_error(F&& load) {
    try {
        load();
    } catch (const candela::Error&) {
    }
}

}  // namespace candela::fuzz
