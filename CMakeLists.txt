cmake_minimum_required(VERSION 3.20)
project(Candela VERSION 0.1.0 DESCRIPTION "Every method of solving the lighting problem, on one scene"
        LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" CANDELA_TOP_LEVEL)
option(CANDELA_BUILD_TESTS "Build the gtest suite" ${CANDELA_TOP_LEVEL})
option(CANDELA_BUILD_BENCH "Build the benchmarks" ${CANDELA_TOP_LEVEL})
option(CANDELA_BUILD_APP "Build the candela command line" ON)
option(CANDELA_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(CANDELA_NATIVE "Tune for this machine's CPU (-march=native)" OFF)
option(CANDELA_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; ASan + UBSan)" OFF)

include(cmake/CandelaDependencies.cmake)

if(CANDELA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CANDELA_FUZZ needs clang's libFuzzer: configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ (Debian packages 'clang' and "
                        "'libclang-rt-14-dev'; scripts/setup-fuzz.sh installs them)")
  endif()
  # Everything, the loaders and the headers compiled into them (stb_image, tinygltf), gets
  # coverage feedback and the sanitizers; every report is fatal, so libFuzzer stops on it.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

add_subdirectory(src/candela)
add_subdirectory(src/candela/dist)  # optional MPI: a render spread over ranks

add_subdirectory(src/candela/app)  # the registry library always; the executable on request
if(CANDELA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CANDELA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CANDELA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(cmake/CandelaInstall.cmake)
