# The robot's controller, built as it would be for the ESP32: no exceptions, no RTTI.
# It depends on nothing but the C++ standard headers; params_json is the host-side loader.
add_library(magnav_firmware
  balance_controller.cpp
  balance_task.cpp
  gyro_calibration.cpp
  hall_estimator.cpp
  ir_estimator.cpp
  mixer.cpp
  navigation_task.cpp
  params.cpp
  pid.cpp
  safety.cpp
  text.cpp
)
target_include_directories(magnav_firmware PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(magnav_firmware PRIVATE -fno-exceptions -fno-rtti)
magnav_warnings(magnav_firmware)

add_library(magnav_firmware_params params_json.cpp)
target_link_libraries(magnav_firmware_params PUBLIC magnav_firmware magnav_core)
magnav_warnings(magnav_firmware_params)

# The sensor-stream replay on the host, to compare with the same replay on the Cortex-M4F
# (firmware/target, scripts/target-check.sh).
add_library(magnav_firmware_stream target/replay.cpp target/hal_stream.cpp)
target_link_libraries(magnav_firmware_stream PUBLIC magnav_firmware)
magnav_warnings(magnav_firmware_stream)
add_executable(magnav_firmware_replay target/main_host.cpp)
target_link_libraries(magnav_firmware_replay PRIVATE magnav_firmware_stream)
magnav_warnings(magnav_firmware_replay)
