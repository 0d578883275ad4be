# libFuzzer targets, built with clang as their own project (scripts/fuzz.sh):
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
cmake_minimum_required(VERSION 3.22)
project(magnav_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(nlohmann_json 3.10 REQUIRED)
set(root ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_library(fuzz_sut STATIC
  ${root}/core/atomic_file.cpp ${root}/core/file_bytes.cpp ${root}/core/json_path.cpp ${root}/core/json_parse.cpp ${root}/core/json_reader.cpp
  ${root}/core/telemetry.cpp ${root}/core/telemetry_read.cpp ${root}/core/csv_dialect.cpp ${root}/core/log_read.cpp
  ${root}/core/bag_poses.cpp ${root}/core/mcap_read.cpp ${root}/core/ros2_message.cpp ${root}/core/ros2_known_types.cpp ${root}/core/db3_read.cpp ${root}/core/telemetry_write.cpp
  ${root}/core/decompress.cpp ${root}/core/ros1_bag.cpp ${root}/core/tf_poses.cpp
  ${root}/core/track.cpp ${root}/core/track_json.cpp ${root}/core/region_rule.cpp ${root}/core/track_segments.cpp ${root}/core/track_crossings.cpp
  ${root}/analysis/limits.cpp ${root}/analysis/check_report.cpp ${root}/analysis/metric_registry.cpp ${root}/core/format.cpp
  ${root}/core/run_status.cpp
  ${root}/firmware/params.cpp ${root}/firmware/params_json.cpp ${root}/firmware/text.cpp)
target_include_directories(fuzz_sut PUBLIC ${root})
find_package(PkgConfig REQUIRED)
pkg_check_modules(BAG_CODECS REQUIRED IMPORTED_TARGET libzstd liblz4 sqlite3 libdeflate)
find_package(BZip2 REQUIRED)
target_link_libraries(fuzz_sut PUBLIC nlohmann_json::nlohmann_json PkgConfig::BAG_CODECS BZip2::BZip2)
target_compile_options(fuzz_sut PUBLIC -fsanitize=fuzzer-no-link,address,undefined -g -O1)
foreach(t telemetry_csv log_text mcap db3 ros1 track_json limits firmware_params)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE fuzz_sut)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined -g -O1)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
