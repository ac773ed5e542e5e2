# trace/: ray-traced renderers (ray casting so far).
list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/raycast.cpp)
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/raycast_test.cpp)
# Whitted ray tracing and the helpers it shares with ray casting.
list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/aov.cpp
  ${CMAKE_CURRENT_LIST_DIR}/camera.cpp
  ${CMAKE_CURRENT_LIST_DIR}/local.cpp
  ${CMAKE_CURRENT_LIST_DIR}/whitted.cpp)
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/whitted_test.cpp)
# Monte Carlo path tracing (trace/path.h) and its BSDFs (trace/bsdf/).
list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/path.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bsdf/material_bsdf.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bsdf/measured/merl.cpp)
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/path_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bsdf/bsdf_test.cpp)
# The physical renderers' lights: emitters, environment, delta lights, selection by power.
list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/distribution.cpp
  ${CMAKE_CURRENT_LIST_DIR}/environment.cpp
  ${CMAKE_CURRENT_LIST_DIR}/lights.cpp)
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/distribution_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/lights_test.cpp)
# The independent and Owen-scrambled Sobol samplers (trace/sampler.h).
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/sampler_test.cpp)
# The AVX-512 lanes of camera.cpp (CameraRays::rays) must round as the scalar code does: no
# contraction of a product and a sum into one fused multiply-add, which AVX-512F offers.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/camera.cpp PROPERTIES
                            COMPILE_OPTIONS -ffp-contract=off)
