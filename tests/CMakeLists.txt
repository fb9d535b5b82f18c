include(Catch)

add_library(test_main OBJECT main.cpp)
target_link_libraries(test_main PUBLIC Catch2::Catch2)

get_filename_component(LE_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_executable(test_embed
  embed/test_read_polygon_soup.cpp
  embed/test_refinable_mesh.cpp
  embed/test_validation.cpp
  embed/test_embedding.cpp
  embed/test_conflicts.cpp
  embed/test_embedding_file.cpp
  embed/test_branch_and_bound.cpp
  embed/test_export.cpp
  embed/invariants.cpp
)
target_link_libraries(test_embed PRIVATE test_main embed::embed embed::io ${VTK_LIBRARIES} TinyGLTF::TinyGLTF)
target_compile_definitions(test_embed PRIVATE
  LE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LE_SHARED_DATA="${LE_SHARED_DATA}")
catch_discover_tests(test_embed)

add_subdirectory(apps)
