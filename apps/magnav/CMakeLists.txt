# The command-line program: option parsing and one library call per verb.
add_executable(magnav main.cpp cmd_track.cpp cmd_analyze.cpp cmd_simulate.cpp cmd_sweep.cpp cmd_figures.cpp cmd_studies.cpp cmd_tune.cpp cmd_validate.cpp)
target_link_libraries(magnav PRIVATE magnav_paper CLI11::CLI11)
target_include_directories(magnav PRIVATE ${PROJECT_SOURCE_DIR})
magnav_warnings(magnav)
# The CLI lives at build/magnav so that scripts and tests find it in one place.
set_target_properties(magnav PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
