add_library(magnav_core
  atomic_file.cpp
  bag_poses.cpp
  concurrency.cpp
  file_bytes.cpp
  format.cpp
  json_path.cpp
  declared_field_json.cpp
  json_parse.cpp
  json_reader.cpp
  paths.cpp
  nelder_mead.cpp
  option_names.cpp
  region_rule.cpp
  segment_rule.cpp
  track_crossings.cpp
  track_segments.cpp
  run_status.cpp
  telemetry.cpp
  telemetry_read.cpp
  csv_dialect.cpp
  log_read.cpp
  mcap_read.cpp
  decompress.cpp
  ros1_bag.cpp
  tf_poses.cpp
  ros2_known_types.cpp
  ros2_message.cpp
  db3_read.cpp
  telemetry_write.cpp
  track.cpp
  track_json.cpp
  track_file.cpp
  track_points.cpp
  track_route.cpp
)
target_include_directories(magnav_core PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
# The bags' chunk compressions (Debian's libzstd and liblz4), their CRC (libdeflate's) and
# rosbag2's SQLite files.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MAGNAV_BAG_CODECS REQUIRED IMPORTED_TARGET libzstd liblz4 sqlite3 libdeflate)
find_package(BZip2 REQUIRED)  # ROS 1 bags' bz2 chunks
target_link_libraries(magnav_core PUBLIC nlohmann_json::nlohmann_json PRIVATE Threads::Threads PkgConfig::MAGNAV_BAG_CODECS
                                                                          BZip2::BZip2)
magnav_warnings(magnav_core)
