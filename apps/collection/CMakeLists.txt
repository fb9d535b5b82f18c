# Shape collections (paper Sec. 5.2): the collection runner (one `embed`
# process per model, statuses, summary) and its apps; Snakefile schedules
# the same jobs with Snakemake.
add_library(collection collection.cpp)
target_include_directories(collection PUBLIC ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(collection PUBLIC embed::embed PRIVATE app_io nlohmann_json::nlohmann_json)

add_executable(embed_collection embed_collection.cpp)
set_target_properties(embed_collection PROPERTIES OUTPUT_NAME embed-collection)
target_link_libraries(embed_collection PRIVATE collection app_io)
# The collection runs `embed` per model from its own directory.
add_dependencies(embed_collection embed_app)

add_executable(make_collection make_collection.cpp)
set_target_properties(make_collection PROPERTIES OUTPUT_NAME make-collection)
# jitter: the landmark walk gives the annotation noise of --landmark-noise.
target_link_libraries(make_collection PRIVATE app_io jitter)

add_executable(make_layout make_layout.cpp)
set_target_properties(make_layout PROPERTIES OUTPUT_NAME make-layout)
target_link_libraries(make_layout PRIVATE app_io)
