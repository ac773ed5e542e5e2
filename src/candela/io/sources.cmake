list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/image.cpp
  ${CMAKE_CURRENT_LIST_DIR}/files.cpp
  ${CMAKE_CURRENT_LIST_DIR}/rgbe.cpp
  ${CMAKE_CURRENT_LIST_DIR}/jpeg.cpp
  ${CMAKE_CURRENT_LIST_DIR}/exr_header.cpp
  ${CMAKE_CURRENT_LIST_DIR}/png_chunks.cpp
  ${CMAKE_CURRENT_LIST_DIR}/obj.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ply.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_spectra.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_envmap.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mitsuba.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mtl_illum.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gltf.cpp
  ${CMAKE_CURRENT_LIST_DIR}/tiny_gltf_impl.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_json.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_json_write.cpp
  ${CMAKE_CURRENT_LIST_DIR}/json_positions.cpp
  ${CMAKE_CURRENT_LIST_DIR}/suggest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/patch_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/checker_bake.cpp
  ${CMAKE_CURRENT_LIST_DIR}/merl.cpp
  ${CMAKE_CURRENT_LIST_DIR}/load.cpp
  ${CMAKE_CURRENT_LIST_DIR}/radiosity_solution.cpp
  ${CMAKE_CURRENT_LIST_DIR}/lightmap_files.cpp)
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/obj_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ply_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_more_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mitsuba_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mtl_illum_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gltf_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_json_test.cpp)
# Image files: EXR AOV channels, HDR/EXR texture errors.
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/image_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/rgbe_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/jpeg_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/exr_header_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/png_chunks_test.cpp)
