# The command-line program: option parsing and one library call per verb. Two
# executables behind one set of verbs: `magnav` links no renderer and starts in a few
# milliseconds; `magnav-render` has every verb and is what magnav execs for the ones that
# draw (render_forwarding.hpp).
add_library(magnav_cli STATIC cli_main.cpp field_options.cpp render_forwarding.cpp cmd_track.cpp cmd_log.cpp cmd_options.cpp options_page.cpp cmd_analyze.cpp cmd_simulate.cpp cmd_sweep.cpp
                              cmd_tune.cpp)
target_link_libraries(magnav_cli PUBLIC magnav_experiments magnav_reporting CLI11::CLI11)
target_include_directories(magnav_cli PUBLIC ${PROJECT_SOURCE_DIR})
magnav_warnings(magnav_cli)
# The verbs parse options and call the libraries (which keep the build's optimisation):
# compiled at -O1, CLI11's and nlohmann-json's headers precompiled, which halves their
# compile time (bench/README.md, "The test command").
function(magnav_cli_compile_fast target)
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>)
  target_precompile_headers(${target} PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <string> <vector>)
endfunction()
magnav_cli_compile_fast(magnav_cli)

add_executable(magnav main.cpp)
target_link_libraries(magnav PRIVATE magnav_cli)
magnav_cli_compile_fast(magnav)
magnav_warnings(magnav)
# The C++ runtime linked in: at start-up the dynamic loader then resolves a few hundred
# symbols of libc instead of thousands of libstdc++'s (6 -> 5 ms for `magnav --version`).
# Not under the sanitizers, whose runtimes want the shared one.
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  target_link_options(magnav PRIVATE -static-libstdc++ -static-libgcc)
endif()
# The CLI lives at build/magnav so that scripts and tests find it in one place.
set_target_properties(magnav PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(MAGNAV_WITH_RENDER)
  add_executable(magnav-render main_render.cpp cmd_figures.cpp cmd_studies.cpp cmd_validate.cpp)
  target_link_libraries(magnav-render PRIVATE magnav_cli magnav_paper)
  magnav_warnings(magnav-render)
  magnav_cli_compile_fast(magnav-render)
  set_target_properties(magnav-render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  # Built with magnav, so that the verbs it forwards always find it.
  add_dependencies(magnav magnav-render)
endif()

# `magnav` with the firmware built as it is for the robot (a*b+c fused, firmware/CMakeLists):
# scripts/target-check.sh flies the paper runs closed loop with it beside `magnav`. The fused
# objects come first and whole, so the linker never reaches the default firmware's.
if(MAGNAV_FIRMWARE_FUSED)
  add_executable(magnav-fused-firmware main.cpp)
  target_link_libraries(magnav-fused-firmware PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,magnav_firmware_fused>" magnav_cli)
  magnav_cli_compile_fast(magnav-fused-firmware)
  magnav_warnings(magnav-fused-firmware)
endif()
