add_library(map
  src/surface_map.cpp
  src/map_file.cpp
)
add_library(map::map ALIAS map)
target_include_directories(map PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(map PUBLIC embed::embed PRIVATE quad::quad CGAL::CGAL)
