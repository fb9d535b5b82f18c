# What is specific to maps between two models: the cross-parameterization,
# its distortion, the map file and texture transfer.
add_library(map
  src/surface_map.cpp
  src/chart_pair.cpp
  src/map_file.cpp
  src/texture_transfer.cpp
)
add_library(map::map ALIAS map)
target_include_directories(map PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(map PUBLIC embed::embed PRIVATE quad::quad CGAL::CGAL Threads::Threads)
