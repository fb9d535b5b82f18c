add_executable(embed_app main.cpp)
set_target_properties(embed_app PROPERTIES OUTPUT_NAME embed)
target_link_libraries(embed_app PRIVATE app_io)
