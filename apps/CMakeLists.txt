add_executable(embed_app embed.cpp)
set_target_properties(embed_app PROPERTIES OUTPUT_NAME embed RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(embed_app PRIVATE embed::embed embed::io CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(embed_bench embed_bench.cpp)
set_target_properties(embed_bench PROPERTIES OUTPUT_NAME embed-bench RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(embed_bench PRIVATE embed::embed embed::io quad::quad map::map CLI11::CLI11)

add_executable(quadmesh quadmesh.cpp)
set_target_properties(quadmesh PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(quadmesh PRIVATE embed::embed embed::io quad::quad CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(crossparam crossparam.cpp)
set_target_properties(crossparam PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(crossparam PRIVATE embed::embed embed::io map::map CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(jitter_experiment jitter_experiment.cpp)
set_target_properties(jitter_experiment PROPERTIES OUTPUT_NAME jitter-experiment RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(jitter_experiment PRIVATE embed::embed embed::io CLI11::CLI11 nlohmann_json::nlohmann_json)
