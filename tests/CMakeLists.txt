# One gtest binary with every module's tests (they sit beside the code they test).
add_executable(candela_tests ${CANDELA_TEST_SOURCES} test_main.cpp cli_test.cpp compare_test.cpp scenes_test.cpp
               ${PROJECT_SOURCE_DIR}/src/candela/app/sheet_test.cpp methods_agree_test.cpp pbrt_scene_test.cpp
               mitsuba_scene_test.cpp convert_test.cpp
               ${PROJECT_SOURCE_DIR}/src/candela/app/output_file_test.cpp
               ${PROJECT_SOURCE_DIR}/src/candela/app/memory_budget_test.cpp
               ${PROJECT_SOURCE_DIR}/src/candela/app/trackball_test.cpp viewer_test.cpp
               ${PROJECT_SOURCE_DIR}/src/candela/dist/frames_test.cpp
               ${PROJECT_SOURCE_DIR}/src/candela/app/view_scene_test.cpp
               hostile_input_test.cpp cli_pbrt_test.cpp)
target_link_libraries(candela_tests PRIVATE candela candela_app GTest::gtest TBB::tbb nlohmann_json::nlohmann_json
                      PkgConfig::OSMESA
                      JPEG::JPEG  # io/jpeg_test.cpp encodes its CMYK and progressive files with libjpeg
                      OpenEXR::OpenEXR)  # io/image_test.cpp writes EXRs with other data windows
target_compile_options(candela_tests PRIVATE -Wall -Wextra)
target_compile_definitions(candela_tests PRIVATE
  CANDELA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CANDELA_FONT_DIR="${CANDELA_FONT_DIR}"
  CANDELA_CLI_PATH="$<$<TARGET_EXISTS:candela_cli>:$<TARGET_FILE:candela_cli>>")
if(TARGET candela_cli)
  add_dependencies(candela_tests candela_cli)  # the CLI tests run the real binary
endif()
if(CANDELA_HAVE_SDL2)
  target_compile_definitions(candela_tests PRIVATE CANDELA_HAVE_SDL2=1)  # viewer_test.cpp
endif()
if(CANDELA_HAVE_IMGUI)
  target_compile_definitions(candela_tests PRIVATE CANDELA_HAVE_IMGUI=1)  # viewer_test.cpp
endif()
include(GoogleTest)
gtest_discover_tests(candela_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

# The OSMesa reference (tests/mesa): a test-only harness, shared with bench/, and the tests that
# compare Candela's rasterizer with Mesa's fixed-function pipeline.
target_sources(candela_tests PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/mesa/osmesa_render.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mesa/osmesa_render_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mesa/mesa_compare_test.cpp)
target_include_directories(candela_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Another CMake project consumes Candela through find_package(Candela CONFIG) and add_subdirectory.
add_test(NAME CMakeConsumer.FindPackageAndAddSubdirectory
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(CMakeConsumer.FindPackageAndAddSubdirectory PROPERTIES TIMEOUT 900)

# The GL façade against Mesa (tests/gl): cases.inc is compiled twice, against OSMesa's <GL/gl.h>
# (mesa_cases.cpp) and against candela/gl/gl.h (candela_cases.cpp), and compared pixel by pixel.
target_sources(candela_tests PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/gl/mesa_cases.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gl/candela_cases.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gl/gl_conformance_test.cpp)

# The examples (examples/): built with the tests, and each run once by ctest.
add_subdirectory(${PROJECT_SOURCE_DIR}/examples ${PROJECT_BINARY_DIR}/examples)
add_test(NAME Examples.GLMaterialWritesPng
         COMMAND gl_material ${PROJECT_BINARY_DIR}/examples/gl_material.png 400 300)

# Rendering across MPI ranks (tests/mpi, docs/distributed.md): only when built with MPI. Each
# test starts mpirun with up to 4 ranks (--oversubscribe) and compares files byte for byte.
if(CANDELA_HAVE_MPI AND TARGET candela_cli)
  set(CANDELA_MPIEXEC "${MPIEXEC_EXECUTABLE}")
  if(NOT CANDELA_MPIEXEC)
    set(CANDELA_MPIEXEC mpirun)
  endif()
  function(candela_mpi_test name)
    add_test(NAME MPI.${name}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_test.sh ${CANDELA_MPIEXEC}
                     $<TARGET_FILE:candela_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${ARGN})
    set_tests_properties(MPI.${name} PROPERTIES TIMEOUT 300 PROCESSORS 2)
  endfunction()
  candela_mpi_test(PathIdenticalOn1To4Ranks identical cornell-box.json path)
  candela_mpi_test(PathGaussianFilterIdenticalOn1To4Ranks identical environment.json path)
  candela_mpi_test(WhittedIdenticalOn1To4Ranks identical cornell-whitted.json whitted)
  candela_mpi_test(RaycastIdenticalOn1To4Ranks identical cornell-box.json raycast)
  candela_mpi_test(RasterIdenticalOn1To4Ranks identical cornell-box.json phong)
  candela_mpi_test(PhotonIdenticalOn1To4Ranks identical cornell-box.json photon)
  candela_mpi_test(SppmIdenticalOn1To4Ranks identical cornell-box.json sppm)
  candela_mpi_test(RadiosityIdenticalOn1To4Ranks identical cornell-box.json radiosity)
  candela_mpi_test(OrbitFramesIdentical orbit)
  candela_mpi_test(TimeLimitStopsEveryRank time-limit)
  candela_mpi_test(SigtermWritesFinishedPasses sigterm)
  candela_mpi_test(DeadRankKeepsOldImage dead-rank)
  candela_mpi_test(BadInputEndsJob bad-input)
endif()

# The trackball example needs a window: viewer_test.cpp runs it under Xvfb.
if(TARGET gl_trackball)
  add_dependencies(candela_tests gl_trackball)
  set_source_files_properties(viewer_test.cpp PROPERTIES COMPILE_DEFINITIONS
                              CANDELA_GL_TRACKBALL_PATH="$<TARGET_FILE:gl_trackball>")
endif()
