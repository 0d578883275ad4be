include(GoogleTest)

# COST (below, on the long tests: their seconds on the reference machine) makes CTest start
# them first, so that on a fresh build, with no timings of its own yet, the two slots finish
# together instead of one long test running alone at the end.
#
# One test program per library, its sources in tests/<library>/, linking that library
# only and labelled with its name: `ctest -L firmware` runs the firmware's tests, which
# build and run without OpenCV, Mesa or FreeType. tests/cli runs the magnav program as a
# user would. The whole suite is the README's test command.
#
# The test code itself only drives the libraries (which keep the build's own optimisation),
# so it is compiled at -O1, and with GoogleTest's and nlohmann-json's headers precompiled:
# together a third of a fresh build's compile time (bench/README.md, "The test command").
# Under the sanitizers (scripts/sanitize.sh --inputs) the libraries are instrumented and
# the test code that drives them need not be: MAGNAV_SANITIZE_TEST_CODE=OFF compiles it
# plain (linked with the sanitizers' runtimes all the same), which halves its compile time.
option(MAGNAV_SANITIZE_TEST_CODE "Instrument the test programs' own code when CMAKE_CXX_FLAGS sanitizes" ON)
function(magnav_test_compile_fast target)
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>)
  if(NOT MAGNAV_SANITIZE_TEST_CODE)
    target_compile_options(${target} PRIVATE -fno-sanitize=all)
  endif()
  target_precompile_headers(${target} PRIVATE <gtest/gtest.h> <nlohmann/json.hpp> <string> <vector>)
endfunction()

function(magnav_test_program name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(magnav_${name}_tests ${T_SOURCES})
  target_link_libraries(magnav_${name}_tests PRIVATE ${T_LIBS} GTest::gtest_main)
  target_include_directories(magnav_${name}_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(magnav_${name}_tests PRIVATE MAGNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  magnav_warnings(magnav_${name}_tests)
  magnav_test_compile_fast(magnav_${name}_tests)
  gtest_discover_tests(magnav_${name}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

magnav_test_program(core LIBS magnav_core SOURCES
  core/test_csv_dialects.cpp core/test_json_path.cpp core/test_log_read.cpp core/test_nelder_mead.cpp core/test_run_status.cpp core/test_telemetry.cpp
  core/test_bag_read.cpp core/test_declared_field.cpp core/test_option_names.cpp core/test_stats.cpp core/test_track.cpp core/test_track_json.cpp core/test_track_route.cpp)
magnav_test_program(firmware LIBS magnav_firmware_params SOURCES
  firmware/test_firmware_control.cpp firmware/test_firmware_estimators.cpp firmware/test_firmware_tasks.cpp)
magnav_test_program(sim LIBS magnav_sim magnav_firmware_stream SOURCES
  sim/test_adaptive_steering.cpp sim/test_junctions.cpp sim/test_plant_residuals.cpp sim/test_rng.cpp sim/test_scenario.cpp sim/test_sim_physics.cpp
  sim/test_simulator.cpp)
magnav_test_program(analysis LIBS magnav_analysis SOURCES analysis/test_analysis.cpp analysis/test_analysis_invariants.cpp
  analysis/test_course_scale.cpp analysis/test_laps.cpp analysis/test_real_logs.cpp analysis/test_user_courses.cpp analysis/test_metric_sets.cpp)
magnav_test_program(reporting LIBS magnav_reporting SOURCES reporting/test_html_report.cpp)
magnav_test_program(experiments LIBS magnav_experiments SOURCES experiments/test_sim_runs.cpp experiments/test_sweep.cpp experiments/test_validation.cpp experiments/test_hypotheses.cpp)

# Its own program: it replaces the global operator new to count allocations.
add_executable(magnav_firmware_heap_test firmware/test_firmware_heap.cpp)
target_link_libraries(magnav_firmware_heap_test PRIVATE magnav_firmware)
target_include_directories(magnav_firmware_heap_test PRIVATE ${PROJECT_SOURCE_DIR})
magnav_warnings(magnav_firmware_heap_test)
add_test(NAME Firmware.NoHeapAfterInit COMMAND magnav_firmware_heap_test)

# The controller must stay microcontroller-ready: no streams, no containers that allocate,
# no exception machinery in the library itself (params_json is the host-side loader).
add_test(NAME Firmware.NoHostOnlyHeaders
  COMMAND sh -c "cd '${PROJECT_SOURCE_DIR}/firmware' && ! grep -nE '#include <(iostream|fstream|sstream|string|vector|map|unordered_map|memory|functional|exception|stdexcept|thread|mutex)>' $(ls *.hpp *.cpp | grep -v params_json)")

# The firmware's tests link no renderer: no OpenCV, no GL, no FreeType.
add_test(NAME Firmware.TestsLinkNoRenderLibraries
  COMMAND sh -c "libs=$(ldd '$<TARGET_FILE:magnav_firmware_tests>') && echo \"$libs\" | grep -q libc.so && ! echo \"$libs\" | grep -iE 'opencv|libGL|OSMesa|libEGL|freetype'")
set_tests_properties(Firmware.NoHeapAfterInit Firmware.NoHostOnlyHeaders Firmware.TestsLinkNoRenderLibraries
  PROPERTIES LABELS firmware)

# The layering the README states in one line, checked against every #include.
add_test(NAME Layout.IncludesFollowTheReadmeLayering
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayering.cmake)
set_tests_properties(Layout.IncludesFollowTheReadmeLayering PROPERTIES LABELS layout)

if(MAGNAV_WITH_RENDER)
  magnav_test_program(render LIBS magnav_render SOURCES render/test_render.cpp render/test_robot_shape.cpp)
  magnav_test_program(views LIBS magnav_views SOURCES views/test_views.cpp)
  magnav_test_program(paper LIBS magnav_paper SOURCES paper/test_paper_figures.cpp)
  magnav_test_program(cli LIBS magnav_core SOURCES cli/test_cli.cpp cli/test_cli_analyze.cpp cli/test_cli_courses.cpp cli/test_cli_bags.cpp)
  target_compile_definitions(magnav_cli_tests PRIVATE MAGNAV_BINARY="$<TARGET_FILE:magnav>")
  add_dependencies(magnav_cli_tests magnav magnav-render)

  # The EGL fallback (for Mesa without OSMesa): the same render tests through EGL surfaceless.
  add_test(NAME Render.ThroughEglSurfaceless COMMAND magnav_render_tests)
  set_tests_properties(Render.ThroughEglSurfaceless PROPERTIES ENVIRONMENT "MAGNAV_GL_PROVIDER=egl" LABELS render)

  # The main job's figures (small): no label left across the data or another label.
  add_test(NAME Render.BundledFiguresHaveNoLabelOverTheDataOrAnotherLabel
           COMMAND ${PROJECT_SOURCE_DIR}/tests/render/bundled_figures_layout.sh $<TARGET_FILE:magnav>)
  set_tests_properties(Render.BundledFiguresHaveNoLabelOverTheDataOrAnotherLabel PROPERTIES LABELS render TIMEOUT 300 COST 30)

  # magnav report's pages in headless Chromium, no network: every figure drawn, every number
  # equal to metrics.json, checks shown as they fall, no sideways overflow on a phone or in
  # print; and the same check failing on pages with a fault put in (tests/report).
  add_test(NAME Report.PagesHoldToTheirRunsInABrowser COMMAND ${PROJECT_SOURCE_DIR}/tests/report/report_in_browser.sh $<TARGET_FILE:magnav>)
  add_test(NAME Report.BrowserCheckFailsOnABrokenPage
           COMMAND ${PROJECT_SOURCE_DIR}/tests/report/browser_check_catches_faults.sh $<TARGET_FILE:magnav>)
  set_tests_properties(Report.PagesHoldToTheirRunsInABrowser Report.BrowserCheckFailsOnABrokenPage
                       PROPERTIES LABELS "cli;browser" TIMEOUT 300 SKIP_RETURN_CODE 77 COST 40)

  if(MAGNAV_WITH_PYTHON)
    # The Python package (python/) against the CLI and independent geometry, under pytest.
    add_test(NAME Python.Package COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
    set_tests_properties(Python.Package PROPERTIES LABELS python TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MAGNAV_BINARY=$<TARGET_FILE:magnav>;MAGNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR};MAGNAV_BUILD_DIR=${PROJECT_BINARY_DIR}")
  endif()

  if(MAGNAV_WITH_PYTHON)
    # Every example of README.md and docs/ run as written, from a scratch folder (tests/docs).
    add_test(NAME Docs.ExamplesRunAsWritten
             COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/docs/run_examples.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${Python_EXECUTABLE})
    set_tests_properties(Docs.ExamplesRunAsWritten PROPERTIES LABELS "cli;docs" TIMEOUT 600 COST 45)
  endif()

  # The model's own regression: the main job's outputs, byte for byte (tests/golden).
  add_test(NAME Regression.OutputsMatchTheRecordedHashes COMMAND ${PROJECT_SOURCE_DIR}/tests/golden/check.sh $<TARGET_FILE:magnav>)
  set_tests_properties(Regression.OutputsMatchTheRecordedHashes PROPERTIES LABELS cli)

  # Sweeps on a cluster scheduler: a private single-node Slurm runs a job array and its merge
  # (scripts/slurm-sweep.sh); skipped, saying why, where Slurm cannot start.
  add_test(NAME Slurm.ArraySweepMergesToTheSingleProcessBytes
           COMMAND ${PROJECT_SOURCE_DIR}/tests/slurm/single_node_sweep.sh $<TARGET_FILE:magnav>)
  set_tests_properties(Slurm.ArraySweepMergesToTheSingleProcessBytes PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 400 COST 12)
endif()

# The firmware cross-built for a Cortex-M4F and run under QEMU on a replayed sensor stream,
# against the host build (scripts/target-check.sh); skipped, saying why, without the
# toolchain or QEMU.
add_test(NAME Target.FirmwareUnderQemuMatchesTheHost
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/target-check.sh --from-ctest ${CMAKE_BINARY_DIR})
set_tests_properties(Target.FirmwareUnderQemuMatchesTheHost PROPERTIES LABELS firmware SKIP_RETURN_CODE 77 TIMEOUT 600 COST 11
                     ENVIRONMENT "MAGNAV_TARGET_BUILD_DIR=${CMAKE_BINARY_DIR}/target")

# The independent engine: the plant against MuJoCo (Debian's libmujoco-dev, installed by
# scripts/setup.sh; -DMAGNAV_WITH_MUJOCO=OFF leaves the cross-check out). Found by hand: the package's CMake config names a qhull include folder the -dev
# package does not install.
if(MAGNAV_WITH_MUJOCO)
  find_library(MUJOCO_LIBRARY mujoco REQUIRED)
  find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
  magnav_test_program(sim_mujoco LIBS magnav_sim ${MUJOCO_LIBRARY} SOURCES sim/test_mujoco_crosscheck.cpp)
  target_include_directories(magnav_sim_mujoco_tests SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
endif()

# The benchmark's peers cannot rot unseen: magnav's plant keeps the declared tolerance at
# its simulator's 5 ms step on the bench's manoeuvre (a regression of the integration, not a
# timing), and the MuJoCo peer builds and runs it.
if(TARGET magnav_bench_plant)
  add_test(NAME Bench.PlantKeepsTheToleranceAtTheSimulatorsStep COMMAND magnav_bench_plant sweep)
  set_tests_properties(Bench.PlantKeepsTheToleranceAtTheSimulatorsStep PROPERTIES
    PASS_REGULAR_EXPRESSION "equal-accuracy step: 5 ms" LABELS bench)
endif()
if(TARGET magnav_bench_mujoco_plant)
  add_test(NAME Bench.MujocoPeerRunsTheManoeuvre COMMAND magnav_bench_mujoco_plant run 2 0)
  set_tests_properties(Bench.MujocoPeerRunsTheManoeuvre PROPERTIES
    PASS_REGULAR_EXPRESSION "5000 steps of 2 ms" LABELS bench)
endif()
