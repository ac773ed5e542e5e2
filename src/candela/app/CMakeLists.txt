# The command line: its subcommands and the registry of methods, as a library the tests link too,
# and the `candela` executable.
add_library(candela_app STATIC methods.cpp render_command.cpp info_command.cpp bake_command.cpp
                               compare_command.cpp sheet.cpp output_file.cpp
                               stop_signals.cpp memory_budget.cpp trackball.cpp)
add_library(Candela::candela_app ALIAS candela_app)
target_link_libraries(candela_app PUBLIC candela)
target_compile_options(candela_app PRIVATE -Wall -Wextra)
# The sheet of `candela compare` sets its text with stb_truetype in DejaVu Sans (fonts-dejavu-core);
# a missing font is an error when the command runs, naming the package.
target_link_libraries(candela_app PRIVATE PkgConfig::STB nlohmann_json::nlohmann_json)
find_path(CANDELA_FONT_DIR DejaVuSans.ttf PATHS /usr/share/fonts/truetype/dejavu NO_DEFAULT_PATH)
if(NOT CANDELA_FONT_DIR)
  message(WARNING "DejaVu Sans not found: `candela compare` needs the Debian package "
                  "'fonts-dejavu-core' (scripts/setup.sh installs it) or --font FILE.ttf")
  set(CANDELA_FONT_DIR /usr/share/fonts/truetype/dejavu)
endif()
target_compile_definitions(candela_app PRIVATE CANDELA_FONT_DIR="${CANDELA_FONT_DIR}")

if(NOT CANDELA_BUILD_APP)
  return()
endif()
add_executable(candela_cli main.cpp)
set_target_properties(candela_cli PROPERTIES OUTPUT_NAME candela)
target_link_libraries(candela_cli PRIVATE candela_app CLI11::CLI11)
target_compile_options(candela_cli PRIVATE -Wall -Wextra)
