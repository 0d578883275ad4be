# The paper's own outputs over the experiments and the renderer: the content of its
# figures, Table I, the videos of its runs, the studies' figures.
add_library(magnav_paper
  fig1_modalities.cpp
  fig2_platform.cpp
  fig3_pendulum.cpp
  fig4_architecture.cpp
  fig5_hall_array.cpp
  fig6_track.cpp
  fig7_mounting.cpp
  fig8_timeline.cpp
  figures_job.cpp
  paper_run.cpp
  part_labels.cpp
  schematic.cpp
  run_figure.cpp
  study_figures.cpp
  table_figure.cpp
  trajectories.cpp
  validate_job.cpp
  validation_figures.cpp
  video_job.cpp
  wording.cpp
)
target_link_libraries(magnav_paper PUBLIC magnav_experiments magnav_views)
magnav_warnings(magnav_paper)
