# radiosity/: meshing, form factors (hemicube, ray cast, analytic), matrix, progressive and
# hierarchical solvers, view-independent display, the baked solution file, light maps (from the
# radiosity solution or from the path tracer).
list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/mesh.cpp
  ${CMAKE_CURRENT_LIST_DIR}/buried.cpp
  ${CMAKE_CURRENT_LIST_DIR}/form_factor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hemicube.cpp
  ${CMAKE_CURRENT_LIST_DIR}/solver.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hierarchical.cpp
  ${CMAKE_CURRENT_LIST_DIR}/adaptive.cpp
  ${CMAKE_CURRENT_LIST_DIR}/display.cpp
  ${CMAKE_CURRENT_LIST_DIR}/radiosity_renderer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/memory.cpp
  ${CMAKE_CURRENT_LIST_DIR}/lightmap.cpp
  ${CMAKE_CURRENT_LIST_DIR}/lightmap_path.cpp)
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/form_factor_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/buried_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/radiosity_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/lightmap_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/lightmap_path_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/adaptive_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/memory_test.cpp)
