# Off-screen 3-D (OSMesa or EGL, both loaded at run time) and OpenCV figures.
find_package(OpenCVComponents REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Freetype REQUIRED)
add_library(magnav_render
  canvas.cpp
  figures.cpp
  gl_api.cpp
  offscreen_gl.cpp
  plot.cpp
  scene.cpp
  video.cpp
)
target_link_libraries(magnav_render
  PUBLIC magnav_analysis magnav_sim OpenCV::core OpenCV::imgproc OpenCV::imgcodecs OpenCV::videoio Eigen3::Eigen
  PRIVATE Freetype::Freetype ${CMAKE_DL_LIBS})
magnav_warnings(magnav_render)
