# The Method and Session interfaces every method implements, and the settings they read.
list(APPEND CANDELA_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/session.cpp
  ${CMAKE_CURRENT_LIST_DIR}/checkpoint.cpp
  ${CMAKE_CURRENT_LIST_DIR}/memory.cpp
  ${CMAKE_CURRENT_LIST_DIR}/settings.cpp)
list(APPEND CANDELA_TEST_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/session_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/checkpoint_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/memory_test.cpp)
