# libFuzzer targets over the libraries that read outside input, built by clang in the
# sanitized build (scripts/sanitized-build.sh: the main project with MAGNAV_FUZZ=ON, every
# object under ASan + UBSan with libFuzzer's coverage); scripts/fuzz.sh runs them.
set(MAGNAV_FUZZ_TARGETS telemetry_csv log_text mcap db3 ros1 track_json limits firmware_params)
foreach(t ${MAGNAV_FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE magnav_analysis magnav_firmware_params)
  target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
