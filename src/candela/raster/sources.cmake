list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/clip.cpp
  ${CMAKE_CURRENT_LIST_DIR}/framebuffer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/rasterizer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/texture.cpp)
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/clip_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/rasterizer_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/texture_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer_test.cpp)
