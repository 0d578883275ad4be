include(GoogleTest)

add_executable(magnav_tests
  test_track.cpp
  test_track_json.cpp
  test_nelder_mead.cpp
  test_telemetry.cpp
  test_cli.cpp
  test_analysis.cpp
  test_cli_analyze.cpp
  test_firmware_control.cpp
  test_firmware_estimators.cpp
  test_firmware_tasks.cpp
  test_sim_physics.cpp
  test_sim_runs.cpp
  test_render.cpp
)
target_link_libraries(magnav_tests PRIVATE magnav_render GTest::gtest_main)
target_include_directories(magnav_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(magnav_tests PRIVATE
  MAGNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MAGNAV_BINARY="$<TARGET_FILE:magnav>")
add_dependencies(magnav_tests magnav)
magnav_warnings(magnav_tests)
gtest_discover_tests(magnav_tests DISCOVERY_TIMEOUT 60)

# Own binary: it replaces the global operator new to count allocations.
add_executable(magnav_firmware_heap_test test_firmware_heap.cpp)
target_link_libraries(magnav_firmware_heap_test PRIVATE magnav_firmware)
target_include_directories(magnav_firmware_heap_test PRIVATE ${PROJECT_SOURCE_DIR})
magnav_warnings(magnav_firmware_heap_test)
add_test(NAME Firmware.NoHeapAfterInit COMMAND magnav_firmware_heap_test)

# The controller must stay microcontroller-ready: no streams, no containers that allocate,
# no exception machinery in the library itself (params_json is the host-side loader).
add_test(NAME Firmware.NoHostOnlyHeaders
  COMMAND sh -c "cd '${PROJECT_SOURCE_DIR}/firmware' && ! grep -nE '#include <(iostream|fstream|sstream|string|vector|map|unordered_map|memory|functional|exception|stdexcept|thread|mutex)>' $(ls *.hpp *.cpp | grep -v params_json)")

# The EGL fallback (for Mesa without OSMesa): the same render tests through EGL surfaceless.
add_test(NAME Render.ThroughEglSurfaceless COMMAND magnav_tests --gtest_filter=Render.*)
set_tests_properties(Render.ThroughEglSurfaceless PROPERTIES ENVIRONMENT "MAGNAV_GL_PROVIDER=egl")
