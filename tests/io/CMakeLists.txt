add_executable(test_io test_export.cpp test_polygon_export.cpp test_textured_export.cpp test_distortion_image.cpp)
target_link_libraries(test_io PRIVATE test_main app_io ${VTK_LIBRARIES} TinyGLTF::TinyGLTF)
target_include_directories(test_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../embed)
target_compile_definitions(test_io PRIVATE LE_SHARED_DATA="${LE_SHARED_DATA}")
catch_discover_tests(test_io)

# The [render] tests skip their rendering part without an X display; run them
# once more under a virtual X server so the renderer itself is exercised.
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME render_under_xvfb
           COMMAND ${XVFB_RUN} -a $<TARGET_FILE:test_io> "[render]")
  if(LE_SANITIZE)
    # Mesa's software driver (swrast_dri.so) is dlclose'd when the X
    # connection closes; LeakSanitizer then reports the driver's remaining
    # allocations with stacks it cannot symbolize (so no suppression can name
    # them). Leak checking is off for this one test only; ASan and UBSan stay on.
    set_tests_properties(render_under_xvfb PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
else()
  # Without it the renderer would go untested while every test passes.
  message(WARNING "xvfb-run not found: render_under_xvfb will fail (scripts/install-deps.sh installs xvfb)")
  add_test(NAME render_under_xvfb COMMAND sh -c "echo 'xvfb-run not found: install xvfb' >&2; exit 1")
endif()
