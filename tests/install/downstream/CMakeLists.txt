# A project outside this repository's build, as a user would write it: it
# sees only what `cmake --install` put under CMAKE_PREFIX_PATH.
cmake_minimum_required(VERSION 3.20)
project(layout_embedding_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(layout_embedding 0.1 REQUIRED CONFIG)

add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE layout_embedding::embed layout_embedding::quad layout_embedding::map)
