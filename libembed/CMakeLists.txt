# The algorithm of the paper: reading and checking the inputs, the refinable
# target, paths, conflicts, greedy orders, branch-and-bound, patches and the
# path network handed to everything downstream. No rendering, no file formats
# beyond reading meshes and the embedding file.
add_library(embed
  src/read_polygon_soup.cpp
  src/read_obj.cpp
  src/read_off.cpp
  src/read_ply.cpp
  src/read_stl.cpp
  src/mesh_validation.cpp
  src/refinable_mesh.cpp
  src/layout.cpp
  src/landmarks.cpp
  src/problem.cpp
  src/embedding.cpp
  src/path_search.cpp
  src/conflicts.cpp
  src/greedy.cpp
  src/search_state.cpp
  src/branch_and_bound.cpp
  src/patches.cpp
  src/embedding_file.cpp
  src/shapes.cpp
  src/run.cpp
  src/path_network.cpp
  src/layout_decimation.cpp
)
add_library(embed::embed ALIAS embed)
target_include_directories(embed PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(embed PUBLIC Eigen3::Eigen OpenMeshCore PRIVATE CGAL::CGAL Threads::Threads)
