list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/film.cpp)
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/film_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/tiles_test.cpp)
# Reconstruction filters (box, Gaussian, Mitchell–Netravali).
list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/filter.cpp)
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/filter_test.cpp)
# The film accumulator and the frame loop (tiles, filtered passes).
list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/frame.cpp
  ${CMAKE_CURRENT_LIST_DIR}/tiles.cpp)
# Image metrics against a reference: mean difference, relMSE (metrics) and LDR-FLIP (flip).
list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/metrics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/flip.cpp)
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/metrics_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/flip_test.cpp)
