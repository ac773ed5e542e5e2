# The command line: its subcommands and the registry of methods, as a library the tests link too,
# and the `candela` executable.
add_library(candela_app STATIC methods.cpp render_command.cpp info_command.cpp bake_command.cpp)
add_library(Candela::candela_app ALIAS candela_app)
target_link_libraries(candela_app PUBLIC candela)
target_compile_options(candela_app PRIVATE -Wall -Wextra)

if(NOT CANDELA_BUILD_APP)
  return()
endif()
add_executable(candela_cli main.cpp)
set_target_properties(candela_cli PROPERTIES OUTPUT_NAME candela)
target_link_libraries(candela_cli PRIVATE candela_app CLI11::CLI11)
target_compile_options(candela_cli PRIVATE -Wall -Wextra)
