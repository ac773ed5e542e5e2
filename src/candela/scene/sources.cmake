list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/scene.cpp
  ${CMAKE_CURRENT_LIST_DIR}/tessellate.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mesh_ops.cpp
  ${CMAKE_CURRENT_LIST_DIR}/loop_subdiv.cpp)
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/scene_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/tessellate_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mesh_ops_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/loop_subdiv_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/texture_filter_test.cpp)
