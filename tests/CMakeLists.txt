include(GoogleTest)

add_executable(magnav_tests
  test_track.cpp
  test_track_json.cpp
  test_telemetry.cpp
  test_cli.cpp
  test_analysis.cpp
  test_cli_analyze.cpp
)
target_link_libraries(magnav_tests PRIVATE magnav_analysis GTest::gtest_main)
target_include_directories(magnav_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(magnav_tests PRIVATE
  MAGNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MAGNAV_BINARY="$<TARGET_FILE:magnav>")
add_dependencies(magnav_tests magnav)
magnav_warnings(magnav_tests)
gtest_discover_tests(magnav_tests DISCOVERY_TIMEOUT 60)
