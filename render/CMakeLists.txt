# Off-screen 3-D (OSMesa or EGL, both loaded at run time) and plots of plain data: a
# track, a telemetry table, a robot's look. Nothing here knows the simulator.
find_package(OpenCVComponents REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Freetype REQUIRED)
add_library(magnav_render
  canvas.cpp
  colormap.cpp
  figure_file.cpp
  filmstrip.cpp
  gl_api.cpp
  label_layout.cpp
  offscreen_gl.cpp
  plot.cpp
  robot_drawing.cpp
  robot_shape.cpp
  run_frames.cpp
  scene.cpp
  track_plot.cpp
  video.cpp
)
target_link_libraries(magnav_render
  PUBLIC magnav_core OpenCV::core OpenCV::imgproc OpenCV::imgcodecs OpenCV::videoio Eigen3::Eigen
  PRIVATE Freetype::Freetype ${CMAKE_DL_LIBS})
magnav_warnings(magnav_render)
