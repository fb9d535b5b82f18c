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

add_executable(make_layout make_layout.cpp)
set_target_properties(make_layout PROPERTIES OUTPUT_NAME make-layout RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(make_layout PRIVATE embed::embed embed::io CLI11::CLI11)

add_executable(embed_collection embed_collection.cpp)
set_target_properties(embed_collection PROPERTIES OUTPUT_NAME embed-collection RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(embed_collection PRIVATE embed::embed embed::io CLI11::CLI11)
# The collection runs `embed` per model from its own directory.
add_dependencies(embed_collection embed_app)

add_executable(make_collection make_collection.cpp)
set_target_properties(make_collection PROPERTIES OUTPUT_NAME make-collection RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(make_collection PRIVATE embed::embed embed::io CLI11::CLI11)

add_executable(jitter_experiment jitter_experiment.cpp)
set_target_properties(jitter_experiment PROPERTIES OUTPUT_NAME jitter-experiment RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(jitter_experiment PRIVATE embed::embed embed::io CLI11::CLI11 nlohmann_json::nlohmann_json)
