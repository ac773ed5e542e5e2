# The command line: its subcommands and the registry of methods, as a library the tests link too,
# and the `candela` executable.
add_library(candela_app STATIC methods.cpp render_command.cpp info_command.cpp bake_command.cpp
                               convert_command.cpp
                               compare_command.cpp sheet.cpp output_file.cpp
                               stop_signals.cpp memory_budget.cpp trackball.cpp
                               view_scene.cpp)
add_library(Candela::candela_app ALIAS candela_app)
target_link_libraries(candela_app PUBLIC candela candela_dist)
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
# `candela view` (SDL2 from Debian's libsdl2-dev): a library of its own, for the executable only,
# so that Candela::candela_app's consumers need no SDL2. Without SDL2 the command says so.
add_library(candela_view STATIC view_command.cpp)
target_link_libraries(candela_view PRIVATE candela_app candela)
target_compile_options(candela_view PRIVATE -Wall -Wextra)
find_package(SDL2 CONFIG QUIET)
if(TARGET SDL2::SDL2)
  target_link_libraries(candela_view PRIVATE SDL2::SDL2)
  target_compile_definitions(candela_view PRIVATE CANDELA_HAVE_SDL2=1)
  set(CANDELA_HAVE_SDL2 ON CACHE INTERNAL "candela view has a window")
else()
  message(WARNING "SDL2 not found: `candela view` is built without a window (install the Debian "
                  "package 'libsdl2-dev', e.g. with scripts/setup.sh)")
  set(CANDELA_HAVE_SDL2 OFF CACHE INTERNAL "candela view has a window")
endif()
# The panel: Dear ImGui from Debian's libimgui-dev (1.86), whose libimgui.a has the SDL2 platform
# backend; it is drawn by our own SDL_Renderer backend (imgui_sdl_renderer.cpp), no OpenGL.
# ImGui's headers are included as system headers (they are not -Wextra clean).
pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
if(TARGET SDL2::SDL2 AND IMGUI_FOUND)
  target_sources(candela_view PRIVATE view_panel.cpp imgui_sdl_renderer.cpp)
  target_include_directories(candela_view SYSTEM PRIVATE ${IMGUI_INCLUDE_DIRS})
  target_link_libraries(candela_view PRIVATE PkgConfig::IMGUI)
  target_compile_definitions(candela_view PRIVATE CANDELA_HAVE_IMGUI=1)
  set(CANDELA_HAVE_IMGUI ON CACHE INTERNAL "candela view has the panel")
elseif(TARGET SDL2::SDL2)
  message(WARNING "Dear ImGui not found: `candela view` is built without its panel (install the "
                  "Debian package 'libimgui-dev', e.g. with scripts/setup.sh)")
  set(CANDELA_HAVE_IMGUI OFF CACHE INTERNAL "candela view has the panel")
endif()

add_executable(candela_cli main.cpp)
set_target_properties(candela_cli PROPERTIES OUTPUT_NAME candela)
target_link_libraries(candela_cli PRIVATE candela_app candela_view candela_mpi CLI11::CLI11)
target_compile_options(candela_cli PRIVATE -Wall -Wextra)
