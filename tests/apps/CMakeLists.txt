add_executable(test_apps test_embed_cli.cpp ../embed/invariants.cpp)
target_link_libraries(test_apps PRIVATE test_main embed::embed embed::io nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
target_include_directories(test_apps PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../embed)
target_compile_definitions(test_apps PRIVATE
  LE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LE_SHARED_DATA="${LE_SHARED_DATA}"
  EMBED_EXE="$<TARGET_FILE:embed_app>")
add_dependencies(test_apps embed_app)
catch_discover_tests(test_apps)

# The Khronos glTF validator (npm package installed by scripts/run-tests.sh).
find_program(NODE_EXECUTABLE node)
set(LE_GLTF_VALIDATOR_MODULES "${PROJECT_BINARY_DIR}/node_modules")
if(NODE_EXECUTABLE AND EXISTS "${LE_GLTF_VALIDATOR_MODULES}/gltf-validator")
  add_test(NAME "embed: glb passes the Khronos glTF validator"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gltf_validator.sh $<TARGET_FILE:embed_app> ${PROJECT_SOURCE_DIR}
                   ${LE_GLTF_VALIDATOR_MODULES})
else()
  message(STATUS "glTF validator not installed; its test is not registered (scripts/run-tests.sh installs it)")
endif()
