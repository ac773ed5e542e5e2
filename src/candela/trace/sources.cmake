# trace/: ray-traced renderers (ray casting so far).
list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/raycast.cpp)
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/raycast_test.cpp)
