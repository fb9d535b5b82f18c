include(Catch)

add_library(test_main OBJECT main.cpp)
target_link_libraries(test_main PUBLIC Catch2::Catch2)
# Catch2's runner (its whole implementation, from the single header) is not
# this project's code: unoptimized and not instrumented, it compiles in a
# fraction of the time (Release 19 -> 11 s; sanitizers 50-79 s at -O1,
# 26 s at -O0, 12 s uninstrumented). Mixing uninstrumented code in is safe
# with GCC and libstdc++ (no container annotations unless asked for); with
# libc++ it would want the runner instrumented too.
target_compile_options(test_main PRIVATE -O0)
if(LE_SANITIZE)
  target_compile_options(test_main PRIVATE -fno-sanitize=all)
endif()

get_filename_component(LE_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

# One folder per library (embed, quad, map, and the apps' io, collection and
# jitter libraries), apps/ for the command lines, install/ for the package.
add_executable(test_embed
  embed/test_read_polygon_soup.cpp
  embed/test_read_stl_and_files.cpp
  embed/test_refinable_mesh.cpp
  embed/test_validation.cpp
  embed/test_layout_snap.cpp
  embed/test_embedding.cpp
  embed/test_conflicts.cpp
  embed/test_embedding_file.cpp
  embed/test_branch_and_bound.cpp
  embed/test_layout_decimation.cpp
  embed/invariants.cpp
)
target_link_libraries(test_embed PRIVATE test_main embed::embed)
target_compile_definitions(test_embed PRIVATE
  LE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LE_SHARED_DATA="${LE_SHARED_DATA}")
catch_discover_tests(test_embed)

add_subdirectory(io)
add_subdirectory(collection)
add_subdirectory(jitter)
add_subdirectory(apps)
add_subdirectory(quad)
add_subdirectory(map)
add_subdirectory(install)
add_subdirectory(python)
