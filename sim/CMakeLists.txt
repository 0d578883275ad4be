add_library(magnav_sim
  hall_model.cpp
  imu_model.cpp
  ir_model.cpp
  plant.cpp
  scenario.cpp
  simulator.cpp
  stepper.cpp
  sweep.cpp
  trace_json.cpp
  strip_field.cpp
)
target_link_libraries(magnav_sim PUBLIC magnav_firmware_params magnav_core)
magnav_warnings(magnav_sim)
find_package(Threads REQUIRED)
target_link_libraries(magnav_sim PUBLIC Threads::Threads)
