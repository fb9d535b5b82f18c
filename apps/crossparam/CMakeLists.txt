add_executable(crossparam main.cpp)
target_link_libraries(crossparam PRIVATE app_io)
