add_executable(embed_bench main.cpp suite.cpp modes.cpp)
set_target_properties(embed_bench PROPERTIES OUTPUT_NAME embed-bench)
target_link_libraries(embed_bench PRIVATE app_io)
