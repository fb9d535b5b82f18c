# What the apps write and how they talk: VTK, glTF and OBJ writers, the
# offscreen renderer, PNG plots, staged output directories, report JSON and
# the shared command line. Apps include it as "io/...".
add_library(app_io
  atomic_output.cpp
  interrupt.cpp
  plots.cpp
  embedding_export.cpp
  checks.cpp
  vtk_writer.cpp
  gltf_writer.cpp
  obj_writer.cpp
  image.cpp
  render.cpp
  view.cpp
  quad_export.cpp
  map_export.cpp
  report.cpp
)
target_include_directories(app_io PUBLIC ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(app_io
  PUBLIC embed::embed quad::quad map::map CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE TinyGLTF::TinyGLTF ${VTK_LIBRARIES} X11::X11)
# RenderingCore/OpenGL2/UI: the offscreen renderer (render_png); OpenGL2 and
# UI provide the X render window through VTK's autoinit factories.
vtk_module_autoinit(TARGETS app_io MODULES ${VTK_LIBRARIES})
