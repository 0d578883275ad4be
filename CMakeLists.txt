cmake_minimum_required(VERSION 3.22)
project(magnav VERSION 0.1.0 LANGUAGES CXX)

# One CMake library per folder, layered as README "Layout" states (a test checks the
# includes): core; firmware over core; sim over firmware; analysis over core; render over
# core; experiments over sim and analysis; paper over experiments and render; the CLI.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MAGNAV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MAGNAV_WERROR "Treat warnings as errors" OFF)
option(MAGNAV_BUILD_BENCH "Build the benchmarks" ON)
# OFF: only core, firmware, sim, analysis, experiments and the render-free magnav with
# their tests, without OpenCV, Mesa or FreeType (e.g. for the firmware's tests on a bare machine).
option(MAGNAV_WITH_RENDER "Build the renderer, the paper's figures and magnav-render (the verbs that draw)" ON)
option(MAGNAV_WITH_MUJOCO "Build the cross-check of the plant against MuJoCo (libmujoco-dev)" ON)
option(MAGNAV_WITH_PYTHON "Build the Python package magnav (pybind11-dev, python3-dev, python3-numpy)" ON)
if(MAGNAV_WITH_PYTHON)
  # The libraries are linked into the Python module, a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  # Debian's Python, whose numpy and pandas the package is tested with, before any other on PATH.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG REQUIRED)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(MagnavWarnings)

find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)

add_subdirectory(core)
add_subdirectory(firmware)
add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(reporting)
add_subdirectory(experiments)
if(MAGNAV_WITH_RENDER)
  add_subdirectory(render)
  add_subdirectory(views)
  add_subdirectory(paper)
endif()
add_subdirectory(apps/magnav)
if(MAGNAV_WITH_PYTHON)
  add_subdirectory(python)
endif()

if(MAGNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The libFuzzer targets (fuzz/), for the sanitized clang build scripts/sanitized-build.sh makes.
option(MAGNAV_FUZZ "Build the libFuzzer targets (clang, with -fsanitize=fuzzer-no-link in CMAKE_CXX_FLAGS)" OFF)
if(MAGNAV_FUZZ)
  add_subdirectory(fuzz)
endif()

if(MAGNAV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
