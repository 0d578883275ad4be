# Experiments over the simulator and the analysis: scoring, sweeps, tuning, studies.
find_package(Threads REQUIRED)
add_library(magnav_experiments
  run_cache.cpp
  sampling.cpp
  scoring.cpp
  simulate_job.cpp
  studies.cpp
  adaptive_study.cpp
  sweep.cpp
  sweep_job.cpp
  sweep_merge.cpp
  tuning.cpp
  validation.cpp
  validation_report.cpp
  validation_spec.cpp
  provenance.cpp
  hypotheses.cpp
)
target_link_libraries(magnav_experiments PUBLIC magnav_sim magnav_analysis PRIVATE Threads::Threads)
magnav_warnings(magnav_experiments)
