# libFuzzer targets, one per loader (tests/fuzz/README.md). Built only with -DCANDELA_FUZZ=ON and
# clang; the top-level CMakeLists.txt then instruments every target for coverage with ASan and
# UBSan, and each target here links libFuzzer's main. `cmake --build B --target fuzz` builds them.
set(CANDELA_FUZZ_TARGETS scene_json obj gltf image radiosity_solution merl pbrt ply mitsuba)
add_library(candela_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(candela_fuzz_support PUBLIC candela)
target_compile_options(candela_fuzz_support PRIVATE -Wall -Wextra)
# stb_image.cpp: the decoders instrumented, linked into every target (not through the static
# library, which the linker would pass over in favour of libstb.so).
add_library(candela_fuzz_stb OBJECT stb_image.cpp)
add_custom_target(fuzz)
foreach(t ${CANDELA_FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cpp $<TARGET_OBJECTS:candela_fuzz_stb>)
  target_link_libraries(fuzz_${t} PRIVATE candela_fuzz_support candela)
  target_compile_options(fuzz_${t} PRIVATE -Wall -Wextra)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz fuzz_${t})
endforeach()
