# The Python module's tests (pytest), when the module is built: one ctest
# per file, run against the build tree's package (build/python) and apps.
if(TARGET layout_embedding_core)
  file(GLOB LE_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
  foreach(test ${LE_PYTHON_TESTS})
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python.${name} COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test})
    set_tests_properties(python.${name} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LE_PYTHON_DIR=${PROJECT_BINARY_DIR}/python;LE_BIN_DIR=${PROJECT_BINARY_DIR}/bin;LE_SHARED_DATA=${LE_SHARED_DATA}")
  endforeach()
endif()
