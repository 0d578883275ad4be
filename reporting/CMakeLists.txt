# What the analysis writes for people and CI: the analyze job (metrics.json, deviation.csv,
# Table I and the regions table, the checks), the report job and its HTML page.
add_library(magnav_reporting
  analyze_job.cpp
  html_report.cpp
  report_job.cpp
  run_files.cpp
  run_notes.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(magnav_reporting PUBLIC magnav_analysis PRIVATE Threads::Threads)
magnav_warnings(magnav_reporting)
