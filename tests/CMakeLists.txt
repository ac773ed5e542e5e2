# One gtest binary with every module's tests (they sit beside the code they test).
add_executable(candela_tests ${CANDELA_TEST_SOURCES} test_main.cpp)
target_link_libraries(candela_tests PRIVATE candela GTest::gtest TBB::tbb nlohmann_json::nlohmann_json
                      PkgConfig::OSMESA)
target_compile_options(candela_tests PRIVATE -Wall -Wextra)
target_compile_definitions(candela_tests PRIVATE
  CANDELA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CANDELA_CLI_PATH="$<$<TARGET_EXISTS:candela_cli>:$<TARGET_FILE:candela_cli>>")
include(GoogleTest)
gtest_discover_tests(candela_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
