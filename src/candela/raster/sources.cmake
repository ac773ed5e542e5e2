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
# The OpenGL fixed-function façade (raster/gl/, public include candela/gl/gl.h).
list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/gl/gl_state.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gl/immediate.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gl/textures.cpp)
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/gl/gl_test.cpp)
