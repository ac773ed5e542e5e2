# The candela library: one target, sources listed per module in each folder's sources.cmake.
set(CANDELA_SOURCES)
set(CANDELA_TEST_SOURCES)
foreach(module core scene film accel render shading raster trace photon radiosity io)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${module}/sources.cmake)
endforeach()
set(CANDELA_TEST_SOURCES ${CANDELA_TEST_SOURCES} PARENT_SCOPE)

add_library(candela STATIC ${CANDELA_SOURCES})
add_library(Candela::candela ALIAS candela)
target_compile_features(candela PUBLIC cxx_std_20)
target_include_directories(candela PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(candela SYSTEM PRIVATE ${CANDELA_TINYGLTF_INCLUDE_DIR})
target_compile_options(candela PRIVATE -Wall -Wextra)
target_link_libraries(candela
  PUBLIC Threads::Threads
  PRIVATE TBB::tbb nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader pugixml::pugixml OpenEXR::OpenEXR
          JPEG::JPEG PkgConfig::STB)
if(CANDELA_NATIVE)
  target_compile_options(candela PRIVATE -march=native)
endif()
if(CANDELA_SANITIZE)
  # Every report is fatal (-fno-sanitize-recover=all): a UBSan finding fails the test that hit it
  # instead of printing and going on.
  target_compile_options(candela PUBLIC -fsanitize=address,undefined -fno-sanitize-recover=all
                                        -fno-omit-frame-pointer)
  target_link_options(candela PUBLIC -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
