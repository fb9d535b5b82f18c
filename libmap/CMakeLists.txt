add_library(map INTERFACE)
add_library(map::map ALIAS map)
target_include_directories(map INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(map INTERFACE embed::embed)
