add_executable(test_apps test_embed_cli.cpp ../embed/invariants.cpp)
target_link_libraries(test_apps PRIVATE test_main embed::embed embed::io nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
target_include_directories(test_apps PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../embed)
target_compile_definitions(test_apps PRIVATE
  LE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LE_SHARED_DATA="${LE_SHARED_DATA}"
  EMBED_EXE="$<TARGET_FILE:embed_app>")
add_dependencies(test_apps embed_app)
catch_discover_tests(test_apps)
