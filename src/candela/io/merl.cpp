#include "candela/io/merl.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "candela/core/error.h"
#include "candela/trace/bsdf/measured/merl.h"

namespace candela::io {

namespace {

[[noreturn]] void malformed(const std::string& path, size_t offset, const std::string& what) {
    throw Error(path, 0, 0, "MERL BRDF: " + what + " at byte offset " + std::to_string(offset));
}

}  // namespace

scene::MeasuredBrdf read_merl(const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw Error(path, 0, 0, "MERL BRDF: cannot open the file");
    const std::streamoff size = in.tellg();
    if (size < 0) throw Error(path, 0, 0, "MERL BRDF: cannot read the file");
    std::vector<char> bytes(static_cast<size_t>(size));
    in.seekg(0);
    if (!in.read(bytes.data(), size)) throw Error(path, 0, 0, "MERL BRDF: cannot read the file");
    if (bytes.size() < 12) malformed(path, bytes.size(), "the header (3 int32) is truncated");
    int32_t dims[3];
    std::memcpy(dims, bytes.data(), 12);
    if (dims[0] != trace::Merl::kThetaH || dims[1] != trace::Merl::kThetaD || dims[2] != trace::Merl::kPhiD) {
        malformed(path, 0,
                  "dimensions " + std::to_string(dims[0]) + "×" + std::to_string(dims[1]) + "×" +
                      std::to_string(dims[2]) + " are not 90×90×180");
    }
    // Only after the check: the product of any three int32 overflows int64 (fuzz_merl found it).
    const int64_t n = int64_t(dims[0]) * dims[1] * dims[2];
    const size_t need = 12 + size_t(n) * 3 * sizeof(double);
    if (bytes.size() < need) {
        // The first double that is missing or incomplete.
        const size_t have = (bytes.size() - 12) / sizeof(double);
        malformed(path, 12 + have * sizeof(double),
                  "truncated: " + std::to_string(bytes.size()) + " bytes, expected " +
                      std::to_string(need) + "; the data ends");
    }
    if (bytes.size() > need) malformed(path, need, "unexpected data after the table");
    std::vector<double> raw(size_t(n) * 3);
    std::memcpy(raw.data(), bytes.data() + 12, raw.size() * sizeof(double));
    for (size_t i = 0; i < raw.size(); ++i) {
        if (!std::isfinite(raw[i])) malformed(path, 12 + i * sizeof(double), "a non-finite value");
    }
    return scene::MeasuredBrdf{path, std::move(raw)};
}

}  // namespace candela::io
