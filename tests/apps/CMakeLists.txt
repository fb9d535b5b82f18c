add_executable(test_apps test_embed_cli.cpp ../embed/invariants.cpp)
target_link_libraries(test_apps PRIVATE test_main embed::embed nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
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
  add_test(NAME "embed, quadmesh, crossparam: glb files pass the Khronos glTF validator"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gltf_validator.sh $<TARGET_FILE:embed_app> $<TARGET_FILE:quadmesh>
                   $<TARGET_FILE:crossparam> ${PROJECT_SOURCE_DIR} ${LE_GLTF_VALIDATOR_MODULES})
else()
  message(STATUS "glTF validator not installed; its test is not registered (scripts/run-tests.sh installs it)")
endif()

add_executable(test_quadmesh_cli test_quadmesh_cli.cpp)
target_link_libraries(test_quadmesh_cli PRIVATE test_main embed::embed nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
target_include_directories(test_quadmesh_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../embed)
target_compile_definitions(test_quadmesh_cli PRIVATE
  LE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LE_SHARED_DATA="${LE_SHARED_DATA}"
  QUADMESH_EXE="$<TARGET_FILE:quadmesh>")
add_dependencies(test_quadmesh_cli quadmesh)
catch_discover_tests(test_quadmesh_cli)

if(XVFB_RUN)
  add_test(NAME "quadmesh and crossparam: render their PNGs under xvfb"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_outputs.sh ${XVFB_RUN} $<TARGET_FILE:quadmesh>
                   $<TARGET_FILE:crossparam> ${PROJECT_SOURCE_DIR} $<TARGET_FILE:embed_app>)
  if(LE_SANITIZE)
    # Mesa's driver leaks on unload; see tests/io/CMakeLists.txt.
    set_tests_properties("quadmesh and crossparam: render their PNGs under xvfb" PROPERTIES
                         ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
else()
  add_test(NAME "quadmesh and crossparam: render their PNGs under xvfb"
           COMMAND sh -c "echo 'xvfb-run not found: install xvfb' >&2; exit 1")
endif()

add_executable(test_crossparam_cli test_crossparam_cli.cpp)
target_link_libraries(test_crossparam_cli PRIVATE test_main embed::embed map::map nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
target_include_directories(test_crossparam_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../embed)
target_compile_definitions(test_crossparam_cli PRIVATE
  LE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LE_SHARED_DATA="${LE_SHARED_DATA}"
  CROSSPARAM_EXE="$<TARGET_FILE:crossparam>")
add_dependencies(test_crossparam_cli crossparam)
catch_discover_tests(test_crossparam_cli)

add_executable(test_collection_cli test_collection_cli.cpp)
target_link_libraries(test_collection_cli PRIVATE test_main embed::embed nlohmann_json::nlohmann_json)
target_include_directories(test_collection_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../embed)
target_compile_definitions(test_collection_cli PRIVATE
  LE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LE_SHARED_DATA="${LE_SHARED_DATA}"
  EMBED_EXE="$<TARGET_FILE:embed_app>"
  MAKE_LAYOUT_EXE="$<TARGET_FILE:make_layout>"
  MAKE_COLLECTION_EXE="$<TARGET_FILE:make_collection>"
  EMBED_COLLECTION_EXE="$<TARGET_FILE:embed_collection>")
add_dependencies(test_collection_cli embed_app make_layout make_collection embed_collection)
catch_discover_tests(test_collection_cli)

# The Snakemake workflow (Debian package snakemake, installed by scripts/install-deps.sh).
find_program(SNAKEMAKE_EXECUTABLE snakemake)
if(SNAKEMAKE_EXECUTABLE)
  add_test(NAME "embed-collection: the Snakemake workflow runs a small collection"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/snakemake_workflow.sh ${SNAKEMAKE_EXECUTABLE}
                   $<TARGET_FILE_DIR:embed_collection> ${PROJECT_SOURCE_DIR})
else()
  message(STATUS "snakemake not found; the workflow test is not registered (scripts/install-deps.sh installs it)")
endif()

add_executable(test_jitter_cli test_jitter_cli.cpp)
target_link_libraries(test_jitter_cli PRIVATE test_main embed::embed nlohmann_json::nlohmann_json)
target_include_directories(test_jitter_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../embed)
target_compile_definitions(test_jitter_cli PRIVATE
  LE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LE_SHARED_DATA="${LE_SHARED_DATA}"
  JITTER_EXE="$<TARGET_FILE:jitter_experiment>")
add_dependencies(test_jitter_cli jitter_experiment)
catch_discover_tests(test_jitter_cli)

# Without its data the suite would print a table of the synthetic cases alone.
add_test(NAME "embed-bench: a missing data folder exits with 2 naming it"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_without_data.sh $<TARGET_FILE:embed_bench>)

# The map mode's pairs: one that runs, the others skipped with a line each.
add_test(NAME "embed-bench --mode map: the make-collection pair runs, pairs without data are skipped"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_map_pairs.sh $<TARGET_FILE:embed_bench> ${LE_SHARED_DATA})

# crossparam's distortion.png pixels, end to end; needs an X display.
add_executable(test_crossparam_render test_crossparam_render.cpp)
target_link_libraries(test_crossparam_render PRIVATE test_main embed::embed nlohmann_json::nlohmann_json ${VTK_LIBRARIES})
target_include_directories(test_crossparam_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../embed ${CMAKE_CURRENT_SOURCE_DIR}/../io)
target_compile_definitions(test_crossparam_render PRIVATE
  LE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LE_SHARED_DATA="${LE_SHARED_DATA}"
  CROSSPARAM_EXE="$<TARGET_FILE:crossparam>")
add_dependencies(test_crossparam_render crossparam)
if(XVFB_RUN)
  add_test(NAME "crossparam: distortion.png shows the distortion (under xvfb)"
           COMMAND ${XVFB_RUN} -a $<TARGET_FILE:test_crossparam_render>)
  if(LE_SANITIZE)
    # Mesa's driver leaks on unload; see tests/io/CMakeLists.txt.
    set_tests_properties("crossparam: distortion.png shows the distortion (under xvfb)" PROPERTIES
                         ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
else()
  add_test(NAME "crossparam: distortion.png shows the distortion (under xvfb)"
           COMMAND sh -c "echo 'xvfb-run not found: install xvfb' >&2; exit 1")
endif()
