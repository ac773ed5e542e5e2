# Example programs: textbook OpenGL 1.x code running on Candela's GL façade. Each is a plain
# executable linking the candela library (the façade needs nothing else).
add_executable(gl_material gl_material/main.cpp)
target_link_libraries(gl_material PRIVATE candela)
target_compile_options(gl_material PRIVATE -Wall -Wextra)
