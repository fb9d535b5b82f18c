add_executable(test_quad test_quad_mesh.cpp test_distortion_solver.cpp test_quad_relaxation.cpp ../embed/invariants.cpp)
target_link_libraries(test_quad PRIVATE test_main embed::embed quad::quad CGAL::CGAL)
target_include_directories(test_quad PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../embed)
target_compile_definitions(test_quad PRIVATE
  LE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LE_SHARED_DATA="${LE_SHARED_DATA}")
catch_discover_tests(test_quad)
