# What the apps write and how they talk: VTK, glTF and OBJ writers, the
# offscreen renderer, PNG plots, staged output directories, report JSON and
# the shared command line. Apps include it as "io/...".
# The part without VTK, glTF or X11, which the Python module links too:
# OBJ writing, staged output, the writers' input checks.
add_library(app_files
  atomic_output.cpp
  checks.cpp
  obj_writer.cpp
)
target_include_directories(app_files PUBLIC ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(app_files PUBLIC embed::embed)

add_library(app_io
  interrupt.cpp
  embedding_export.cpp
  plots.cpp
  vtk_writer.cpp
  gltf_writer.cpp
  image.cpp
  render.cpp
  view.cpp
  quad_export.cpp
  map_export.cpp
  distortion_colors.cpp
  distortion_image.cpp
  report.cpp
)
target_include_directories(app_io PUBLIC ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(app_io
  PUBLIC app_files embed::embed quad::quad map::map CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE TinyGLTF::TinyGLTF ${VTK_LIBRARIES} X11::X11)
# RenderingCore/OpenGL2/UI: the offscreen renderer (render_png); OpenGL2 and
# UI provide the X render window through VTK's autoinit factories.
vtk_module_autoinit(TARGETS app_io MODULES ${VTK_LIBRARIES})
