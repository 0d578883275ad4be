# Benchmarks: speed goals live here, not in timed unit tests (shared machines are noisy).
# Run them with scripts/bench.sh.
find_package(benchmark REQUIRED)
add_executable(magnav_bench_analysis bench_analysis.cpp)
target_link_libraries(magnav_bench_analysis PRIVATE magnav_analysis benchmark::benchmark)
target_compile_definitions(magnav_bench_analysis PRIVATE MAGNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
magnav_warnings(magnav_bench_analysis)

add_executable(magnav_bench_sim bench_sim.cpp)
target_link_libraries(magnav_bench_sim PRIVATE magnav_sim benchmark::benchmark)
target_compile_definitions(magnav_bench_sim PRIVATE MAGNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
magnav_warnings(magnav_bench_sim)

if(MAGNAV_WITH_RENDER)
add_executable(magnav_bench_render bench_render.cpp)
target_link_libraries(magnav_bench_render PRIVATE magnav_render benchmark::benchmark)
target_compile_definitions(magnav_bench_render PRIVATE MAGNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
magnav_warnings(magnav_bench_render)
endif()

# magnav's plant in the equal-accuracy comparison with MuJoCo's (bench/twip_manoeuvre.hpp).
add_executable(magnav_bench_plant magnav_twip_plant.cpp)
target_link_libraries(magnav_bench_plant PRIVATE magnav_sim)
magnav_warnings(magnav_bench_plant)

# MuJoCo's plant, the peer of magnav_bench_plant (scripts/bench.sh), where MuJoCo is found.
find_library(MAGNAV_BENCH_MUJOCO_LIBRARY mujoco)
find_path(MAGNAV_BENCH_MUJOCO_INCLUDE mujoco/mujoco.h)
if(MAGNAV_BENCH_MUJOCO_LIBRARY AND MAGNAV_BENCH_MUJOCO_INCLUDE)
  add_executable(magnav_bench_mujoco_plant mujoco_twip_plant.cpp)
  target_include_directories(magnav_bench_mujoco_plant PRIVATE ${PROJECT_SOURCE_DIR})
  target_include_directories(magnav_bench_mujoco_plant SYSTEM PRIVATE ${MAGNAV_BENCH_MUJOCO_INCLUDE})
  target_link_libraries(magnav_bench_mujoco_plant PRIVATE ${MAGNAV_BENCH_MUJOCO_LIBRARY})
  magnav_warnings(magnav_bench_mujoco_plant)
endif()

# The bag benchmark's bag and its CSV twin, and the decompressor's own speed (scripts/bench.sh).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MAGNAV_BENCH_ZSTD REQUIRED IMPORTED_TARGET libzstd)
add_executable(magnav_bench_bag bench_bag.cpp)
target_link_libraries(magnav_bench_bag PRIVATE magnav_core PkgConfig::MAGNAV_BENCH_ZSTD)
magnav_warnings(magnav_bench_bag)
