# The unchanged firmware sources cross-built for a Cortex-M4F (QEMU's mps2-an386), with a
# bare-metal harness that replays a sensor stream through both tasks. Configure with the
# toolchain file (scripts/target-check.sh does):
#   cmake -S firmware/target -B build-target -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-cortex-m4f.cmake
cmake_minimum_required(VERSION 3.20)
project(magnav_firmware_target C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
get_filename_component(MAGNAV_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

# Every firmware source but the host-side JSON loader.
file(GLOB MAGNAV_FIRMWARE_SOURCES CONFIGURE_DEPENDS ${MAGNAV_ROOT}/firmware/*.cpp)
list(FILTER MAGNAV_FIRMWARE_SOURCES EXCLUDE REGEX "params_json\\.cpp$")

set(MAGNAV_REPLAY_SECONDS 10 CACHE STRING "seconds of the sensor stream replayed")
add_executable(magnav_firmware_target ${MAGNAV_FIRMWARE_SOURCES} replay.cpp hal_stream.cpp startup.cpp semihosting.cpp main_target.cpp)
set_target_properties(magnav_firmware_target PROPERTIES SUFFIX ".elf")
target_include_directories(magnav_firmware_target PRIVATE ${MAGNAV_ROOT})
target_compile_definitions(magnav_firmware_target PRIVATE MAGNAV_REPLAY_SECONDS=${MAGNAV_REPLAY_SECONDS})
target_compile_options(magnav_firmware_target PRIVATE -O2 -Wall -Wextra -fstack-usage)
# GCC for Arm fuses a*b+c into one vfma (one rounding); the host's x86-64 build rounds
# twice. OFF (the default) builds what a robot would run; ON rounds as the host does, and
# then the replay's commands must agree bit for bit.
option(MAGNAV_TARGET_NO_FMA "no fused multiply-add: round every operation as the host does" OFF)
if(MAGNAV_TARGET_NO_FMA)
  target_compile_options(magnav_firmware_target PRIVATE -ffp-contract=off)
endif()
# A recorded HAL stream (`magnav simulate --record-hal`), linked into flash as read-only
# data: the harness replays it instead of the synthetic stream.
set(MAGNAV_STREAM_FILE "" CACHE FILEPATH "hal-stream.bin to replay (empty: the synthetic stream)")
if(MAGNAV_STREAM_FILE)
  # .incbin from an assembly file built with the same flags (an objcopy'd binary would
  # carry no EABI attributes and not link).
  enable_language(ASM)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/hal_stream_data.S
       "  .section .rodata.hal_stream,\"a\"\n  .balign 4\n  .global _binary_hal_stream_bin_start\n"
       "_binary_hal_stream_bin_start:\n  .incbin \"${MAGNAV_STREAM_FILE}\"\n"
       "  .global _binary_hal_stream_bin_end\n_binary_hal_stream_bin_end:\n")
  set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/hal_stream_data.S PROPERTIES OBJECT_DEPENDS ${MAGNAV_STREAM_FILE})
  target_sources(magnav_firmware_target PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/hal_stream_data.S)
  target_compile_definitions(magnav_firmware_target PRIVATE MAGNAV_REPLAY_STREAM=1)
endif()

# No heap: any reference to malloc or operator new fails the link (nothing defines the
# __wrap_ symbols they are redirected to).
target_link_options(magnav_firmware_target PRIVATE
  -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld
  -Wl,--wrap=malloc -Wl,--wrap=_malloc_r -Wl,--wrap=calloc -Wl,--wrap=_calloc_r
  -Wl,--wrap=realloc -Wl,--wrap=_realloc_r -Wl,--wrap=_Znwj -Wl,--wrap=_Znaj
  -Wl,--wrap=_ZnwjRKSt9nothrow_t -Wl,--wrap=_ZnajRKSt9nothrow_t
  -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/magnav_firmware_target.map)
