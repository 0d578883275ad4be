# Figures and videos of any analysed run, simulated or logged: the analysis's results
# drawn by the renderer, without the simulator.
add_library(magnav_views
  jobs.cpp
  log_playback.cpp
  run_figures.cpp
)
target_link_libraries(magnav_views PUBLIC magnav_reporting magnav_render)
magnav_warnings(magnav_views)
