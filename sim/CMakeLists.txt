# The robot, its sensors, the track and the light, simulated; the firmware runs inside.
add_library(magnav_sim
  end_monitor.cpp
  ground_truth.cpp
  hal_recording.cpp
  hall_model.cpp
  floor_roughness.cpp
  imu_model.cpp
  ir_model.cpp
  line_sensors.cpp
  tag_reader.cpp
  plant.cpp
  robot_physics.cpp
  run_result.cpp
  scenario.cpp
  scenario_fields.cpp
  scheduler.cpp
  simulator.cpp
  stepper.cpp
  strip_field.cpp
  telemetry_recorder.cpp
  trace_json.cpp
)
target_link_libraries(magnav_sim PUBLIC magnav_firmware_params magnav_core)
magnav_warnings(magnav_sim)
