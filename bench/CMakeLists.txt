# Benchmarks (Google Benchmark). candela_raster_bench times Candela's rasterizer against Mesa's
# (OSMesa) on a 1M-triangle mesh at 1920x1080; bench/raster_vs_mesa.sh runs it with repetitions.
# The OSMesa harness is test-only code in tests/mesa/, compiled in here too so that the benchmark
# builds without the tests.
add_executable(candela_raster_bench
  raster_bench.cpp
  ${PROJECT_SOURCE_DIR}/tests/mesa/osmesa_render.cpp)
target_include_directories(candela_raster_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(candela_raster_bench PRIVATE candela benchmark::benchmark PkgConfig::OSMESA)
target_compile_options(candela_raster_bench PRIVATE -Wall -Wextra)
if(CANDELA_NATIVE)
  target_compile_options(candela_raster_bench PRIVATE -march=native)
endif()

# accel_bench: Candela's BVH, grid and octree against Embree 3 (the peer, when installed by
# bench/setup-peers.sh). Prints the table; --json FILE writes one record per case.
add_executable(accel_bench accel_bench.cpp)
target_link_libraries(accel_bench PRIVATE candela TBB::tbb tinyobjloader::tinyobjloader)
target_compile_options(accel_bench PRIVATE -Wall -Wextra)
target_compile_definitions(accel_bench PRIVATE CANDELA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(embree 3 CONFIG QUIET)
if(embree_FOUND AND TARGET embree)
  target_link_libraries(accel_bench PRIVATE embree)
  target_compile_definitions(accel_bench PRIVATE CANDELA_BENCH_EMBREE=1)
endif()

# gl_bench: the same immediate-mode GL program (a 1M-triangle GL_SMOOTH sphere at 1920x1080)
# through Candela's GL façade and through Mesa (OSMesa), with the ratio of their frame times.
add_executable(gl_bench gl_bench.cpp ${PROJECT_SOURCE_DIR}/tests/mesa/osmesa_render.cpp)
target_include_directories(gl_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(gl_bench PRIVATE candela benchmark::benchmark PkgConfig::OSMESA)
target_compile_options(gl_bench PRIVATE -Wall -Wextra)

# exr_compare: means, relative mean difference and RMSE of linear EXR images, for
# bench/cycles_vs_candela.sh (Candela's path tracer against Blender Cycles).
add_executable(exr_compare exr_compare.cpp)
target_link_libraries(exr_compare PRIVATE OpenEXR::OpenEXR)
target_compile_options(exr_compare PRIVATE -Wall -Wextra)

# radiosity_bench: progressive (hemicube) against hierarchical radiosity on the Cornell box at
# ~1k, 10k, 100k elements; radiosity_plot draws its CSV as a log-log PNG (no plotting package).
# bench/radiosity_scaling.sh runs both and writes the table and plot for docs/radiosity.md.
add_executable(radiosity_bench radiosity_bench.cpp)
target_link_libraries(radiosity_bench PRIVATE candela)
target_compile_options(radiosity_bench PRIVATE -Wall -Wextra)
target_compile_definitions(radiosity_bench PRIVATE CANDELA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(radiosity_plot radiosity_plot.cpp)
target_link_libraries(radiosity_plot PRIVATE candela)
target_compile_options(radiosity_plot PRIVATE -Wall -Wextra)

# photon_bench: the photon kd-trees (nanoflann against photon/kd_tree.h: build time, k-nearest
# queries per second) and photons traced per second, at 10^5, 10^6, 10^7 photons;
# bench/photon_scaling.sh runs it and draws docs/images/photon-scaling.svg.
add_executable(photon_bench photon_bench.cpp)
target_include_directories(photon_bench SYSTEM PRIVATE ${CANDELA_NANOFLANN_INCLUDE_DIR})
target_link_libraries(photon_bench PRIVATE candela benchmark::benchmark)
target_compile_options(photon_bench PRIVATE -Wall -Wextra)
target_compile_definitions(photon_bench PRIVATE CANDELA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# exr_relmse: relMSE of EXR images against a reference over the image and a rectangle, for
# bench/sppm_vs_path.sh (SPPM against the path tracer at equal time).
add_executable(exr_relmse exr_relmse.cpp)
target_link_libraries(exr_relmse PRIVATE candela)
target_compile_options(exr_relmse PRIVATE -Wall -Wextra)

# load_bench: OBJ, binary PLY and pbrt trianglemesh load speed (MB/s, triangles/s) beside
# tinyobjloader's own parse of the same OBJ; generates its meshes in /tmp and removes them.
add_executable(load_bench load_bench.cpp)
target_link_libraries(load_bench PRIVATE candela tinyobjloader::tinyobjloader)
target_compile_options(load_bench PRIVATE -Wall -Wextra)
# candela_soak: every example scene by every method, 100 rounds in one process through the
# session API, with the process's RSS at the start, after round 1 and at the end (bench/soak.cpp).
add_executable(candela_soak soak.cpp)
target_link_libraries(candela_soak PRIVATE candela_app candela)
target_compile_options(candela_soak PRIVATE -Wall -Wextra)
target_compile_definitions(candela_soak PRIVATE CANDELA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
