# The robot's controller, built as it would be for the ESP32: no exceptions, no RTTI.
# It depends on nothing but the C++ standard headers; params_json is the host-side loader.
set(MAGNAV_FIRMWARE_SOURCES
  balance_controller.cpp
  balance_task.cpp
  gyro_calibration.cpp
  hall_estimator.cpp
  ir_estimator.cpp
  mixer.cpp
  navigation_task.cpp
  params.cpp
  pid.cpp
  route.cpp
  safety.cpp
  text.cpp
)
add_library(magnav_firmware ${MAGNAV_FIRMWARE_SOURCES})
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
add_executable(magnav_firmware_replay ${PROJECT_SOURCE_DIR}/apps/firmware_replay/main.cpp)
target_link_libraries(magnav_firmware_replay PRIVATE magnav_firmware_stream)
magnav_warnings(magnav_firmware_replay)

# The firmware as GCC for Arm builds it for the robot: a*b+c fused into one rounding (vfma),
# here with x86-64's FMA instructions. scripts/target-check.sh shows that its replay equals
# the Cortex-M4F's bit for bit, and then flies the paper runs closed loop with it
# (magnav-fused-firmware, apps/magnav) to bound what fusing changes in a run. Needs a CPU
# with FMA to run (the check skips that part without one).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(MAGNAV_FIRMWARE_FUSED ON CACHE INTERNAL "")
  add_library(magnav_firmware_fused STATIC ${MAGNAV_FIRMWARE_SOURCES})
  target_include_directories(magnav_firmware_fused PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(magnav_firmware_fused PRIVATE -fno-exceptions -fno-rtti -mfma -ffp-contract=fast)
  magnav_warnings(magnav_firmware_fused)
  add_executable(magnav_firmware_replay_fused ${PROJECT_SOURCE_DIR}/apps/firmware_replay/main.cpp target/replay.cpp target/hal_stream.cpp)
  target_compile_options(magnav_firmware_replay_fused PRIVATE -mfma -ffp-contract=fast)
  target_link_libraries(magnav_firmware_replay_fused PRIVATE magnav_firmware_fused)
  magnav_warnings(magnav_firmware_replay_fused)
else()
  set(MAGNAV_FIRMWARE_FUSED OFF CACHE INTERNAL "")
endif()
