# The robustness experiment (paper Fig. 13): landmark walks, cost jumps and
# the experiment loop, as a library for the app and its tests.
add_library(jitter
  landmark_walk.cpp
  cost_jumps.cpp
  jitter_experiment.cpp
)
target_include_directories(jitter PUBLIC ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(jitter PUBLIC embed::embed)

add_executable(jitter_experiment main.cpp jitter_report.cpp)
set_target_properties(jitter_experiment PROPERTIES OUTPUT_NAME jitter-experiment)
target_link_libraries(jitter_experiment PRIVATE jitter app_io)
