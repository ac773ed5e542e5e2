# accel/: ray–shape intersection and the acceleration structures behind accel::Intersector.
set(CANDELA_ACCEL_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/bezier.cpp
  ${CMAKE_CURRENT_LIST_DIR}/brute.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bvh.cpp
  ${CMAKE_CURRENT_LIST_DIR}/culling.cpp
  ${CMAKE_CURRENT_LIST_DIR}/direct.cpp
  ${CMAKE_CURRENT_LIST_DIR}/geometry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/grid.cpp
  ${CMAKE_CURRENT_LIST_DIR}/intersector.cpp
  ${CMAKE_CURRENT_LIST_DIR}/octree.cpp
  ${CMAKE_CURRENT_LIST_DIR}/primitives.cpp
  ${CMAKE_CURRENT_LIST_DIR}/shapes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/small.cpp)

# Embree 3 is optional: the backend (and the benchmark peer) exist only when it is installed
# (bench/setup-peers.sh installs libembree-dev; scripts/setup.sh does not).
find_package(embree 3 CONFIG QUIET)
if(embree_FOUND AND TARGET embree)
  list(APPEND CANDELA_ACCEL_SOURCES ${CMAKE_CURRENT_LIST_DIR}/embree.cpp)
  set(CANDELA_HAVE_EMBREE ON)
  message(STATUS "Candela: Embree ${embree_VERSION} found, building the embree backend")
  # The library target does not exist yet while this file is read: link once it does. The
  # library file's path (not the imported target) keeps installed CandelaConfig.cmake consumers
  # free of a find_dependency(embree).
  function(candela_accel_link_embree)
    get_target_property(_inc embree INTERFACE_INCLUDE_DIRECTORIES)
    get_target_property(_loc embree IMPORTED_LOCATION_RELEASE)
    if(NOT _loc)
      get_target_property(_cfgs embree IMPORTED_CONFIGURATIONS)
      list(GET _cfgs 0 _cfg)
      get_target_property(_loc embree IMPORTED_LOCATION_${_cfg})
    endif()
    target_include_directories(candela SYSTEM PRIVATE ${_inc})
    target_link_libraries(candela PRIVATE ${_loc})
    target_compile_definitions(candela PRIVATE CANDELA_HAVE_EMBREE=1)
  endfunction()
  cmake_language(DEFER CALL candela_accel_link_embree)
else()
  set(CANDELA_HAVE_EMBREE OFF)
endif()

# Watertightness needs the edge functions evaluated exactly as written: no fused multiply-add
# contraction (which -march=native would otherwise allow).
set_source_files_properties(${CANDELA_ACCEL_SOURCES} PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

list(APPEND CANDELA_SOURCES ${CANDELA_ACCEL_SOURCES})
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/accel_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bezier_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/shapes_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/small_test.cpp)
