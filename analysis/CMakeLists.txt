add_library(magnav_analysis
  align.cpp
  align_pass.cpp
  analyze.cpp
  check_report.cpp
  deviation.cpp
  route_taken.cpp
  metrics_json.cpp
  limits.cpp
  metric_paths.cpp
  metric_registry.cpp
  metrics.cpp
  metric_sets.cpp
  plausibility.cpp
  set_membership.cpp
  report.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(magnav_analysis PUBLIC magnav_core PRIVATE Threads::Threads)
magnav_warnings(magnav_analysis)
