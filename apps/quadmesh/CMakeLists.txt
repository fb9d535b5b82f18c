add_executable(quadmesh main.cpp)
target_link_libraries(quadmesh PRIVATE app_io)
