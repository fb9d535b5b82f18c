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
  embed/test_polygon_export.cpp
  embed/test_textured_export.cpp
  embed/test_layout_decimation.cpp
  embed/test_collection.cpp
  embed/test_landmark_walk.cpp
  embed/test_jitter_experiment.cpp
  embed/invariants.cpp
)
target_link_libraries(test_embed PRIVATE test_main embed::embed embed::io ${VTK_LIBRARIES} TinyGLTF::TinyGLTF)
target_compile_definitions(test_embed PRIVATE
  LE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LE_SHARED_DATA="${LE_SHARED_DATA}")
catch_discover_tests(test_embed)

# The [render] tests skip their rendering part without an X display; run them
# once more under a virtual X server so the renderer itself is exercised.
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME render_under_xvfb
           COMMAND ${XVFB_RUN} -a $<TARGET_FILE:test_embed> "[render]")
  if(LE_SANITIZE)
    # Mesa's software driver (swrast_dri.so) is dlclose'd when the X
    # connection closes; LeakSanitizer then reports the driver's remaining
    # allocations with stacks it cannot symbolize (so no suppression can name
    # them). Leak checking is off for this one test only; ASan and UBSan stay on.
    set_tests_properties(render_under_xvfb PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
else()
  message(STATUS "xvfb-run not found: the [render] tests will not render")
endif()

add_subdirectory(apps)
add_subdirectory(quad)
add_subdirectory(map)
