// libFuzzer target: the MERL measured BRDF reader (io/merl.h). A valid table is 35 MB (90×90×180×3 doubles), past
// any -max_len worth fuzzing with: this exercises the header, size and value checks.
#include "candela/io/merl.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path =
        candela::fuzz::write_scratch("fuzz.binary", candela::fuzz::as_view(data, size));
    candela::fuzz::expect_loaded_or_error([&] { candela::io::read_merl(path); });
    return 0;
}
