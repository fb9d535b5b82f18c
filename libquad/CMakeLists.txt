# Maps of the embedded patches and what is built on them: the Tutte map of a
# disk, path smoothing, patch parametrizations, quad meshes and their quality.
add_library(quad
  src/tutte_map.cpp
  src/smoothing.cpp
  src/patch_parametrization.cpp
  src/quad_layout_refinement.cpp
  src/quad_mesh.cpp
  src/piece_counts.cpp
  src/quality.cpp
  src/quad_relaxation.cpp
  src/quad_untangling.cpp
  src/seamless_parametrization.cpp
  src/distortion_solver.cpp
)
add_library(quad::quad ALIAS quad)
target_include_directories(quad PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(quad PUBLIC embed::embed PRIVATE CGAL::CGAL)
