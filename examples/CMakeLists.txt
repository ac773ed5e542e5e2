# Example programs: textbook OpenGL 1.x code running on Candela's GL façade. Each is a plain
# executable linking the candela library (the façade needs nothing else).
add_executable(gl_material gl_material/main.cpp)
target_link_libraries(gl_material PRIVATE candela)
target_compile_options(gl_material PRIVATE -Wall -Wextra)

# The lecture's trackball program on the façade, with SDL2 (Debian libsdl2-dev) for the window and
# the mouse; built where SDL2 is (as `candela view` is).
find_package(SDL2 CONFIG QUIET)
if(TARGET SDL2::SDL2)
  add_executable(gl_trackball gl_trackball/main.cpp)
  target_link_libraries(gl_trackball PRIVATE candela SDL2::SDL2)
  target_compile_options(gl_trackball PRIVATE -Wall -Wextra)
endif()
