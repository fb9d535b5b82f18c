add_library(quad INTERFACE)
add_library(quad::quad ALIAS quad)
target_include_directories(quad INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(quad INTERFACE embed::embed)
