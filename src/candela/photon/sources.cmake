# photon/: photon mapping (photon/photon.h) — photon tracing, the photon maps on Candela's own
# kd-tree (photon/kd_tree.h), density estimation and final gathering; stochastic progressive
# photon mapping (photon/sppm.h).
list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/photon.cpp
  ${CMAKE_CURRENT_LIST_DIR}/kd_tree.cpp
  ${CMAKE_CURRENT_LIST_DIR}/photon_map.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sppm.cpp)
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/kd_tree_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/photon_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sppm_test.cpp)
