// libFuzzer target: the baked radiosity solution reader (io/radiosity_solution.h).
#include "candela/io/radiosity_solution.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path =
        candela::fuzz::write_scratch("fuzz.radiosity", candela::fuzz::as_view(data, size));
    candela::fuzz::expect_loaded_or_error([&] { candela::radiosity::read_solution(path); });
    return 0;
}
