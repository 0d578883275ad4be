add_library(magnav_analysis
  align.cpp
  analyze.cpp
  analyze_job.cpp
  check_report.cpp
  deviation.cpp
  metrics_json.cpp
  limits.cpp
  metrics.cpp
  report.cpp
)
target_link_libraries(magnav_analysis PUBLIC magnav_core)
magnav_warnings(magnav_analysis)
