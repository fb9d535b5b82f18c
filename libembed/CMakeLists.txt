# Core algorithms: no rendering or file-format dependencies beyond reading meshes.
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
  src/disk_map.cpp
  src/smoothing.cpp
  src/layout_decimation.cpp
  src/landmark_walk.cpp
  src/cost_jumps.cpp
  src/jitter_experiment.cpp
)
add_library(embed::embed ALIAS embed)
target_include_directories(embed PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(embed PUBLIC Eigen3::Eigen OpenMeshCore PRIVATE CGAL::CGAL Threads::Threads)

# Writers for VTK, glTF, OBJ; kept apart so the core does not link VTK.
add_library(embed_io
  src/io/export.cpp
  src/io/atomic_output.cpp
  src/io/embedding_export.cpp
  src/io/bounds_plot.cpp
  src/io/polygon_export.cpp
  src/io/textured_export.cpp
  src/io/collection.cpp
)
add_library(embed::io ALIAS embed_io)
target_include_directories(embed_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(embed_io PUBLIC embed::embed PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json ${VTK_LIBRARIES} X11::X11)
vtk_module_autoinit(TARGETS embed_io MODULES ${VTK_LIBRARIES})
