add_executable(candela_cli main.cpp render_command.cpp info_command.cpp bake_command.cpp)
set_target_properties(candela_cli PROPERTIES OUTPUT_NAME candela)
target_link_libraries(candela_cli PRIVATE candela CLI11::CLI11)
target_compile_options(candela_cli PRIVATE -Wall -Wextra)
