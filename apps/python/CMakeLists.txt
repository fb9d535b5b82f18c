# The Python module layout_embedding: nanobind bindings over the same
# libraries the apps use (not VTK: apps/io's app_files only). Built here, in
# the main build, whenever nanobind is found for the configured Python, so
# that one compile of the libraries serves the apps, the tests and the
# module; `pip install .` (scikit-build-core, pyproject.toml) builds only the
# target `layout_embedding_core` and installs the component `python`.
# Needs position-independent libraries: a shared module links them.
set_target_properties(embed quad map app_files PROPERTIES POSITION_INDEPENDENT_CODE ON)

nanobind_add_module(layout_embedding_core NB_STATIC module.cpp)
set_target_properties(layout_embedding_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/layout_embedding)
target_link_libraries(layout_embedding_core PRIVATE embed::embed quad::quad map::map app_files)

# The pure-Python part next to the module, so that build/python is an
# importable tree for the tests (PYTHONPATH) without installing.
set(LE_PYTHON_SOURCES layout_embedding/__init__.py)
foreach(f ${LE_PYTHON_SOURCES})
  add_custom_command(TARGET layout_embedding_core POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${f}
            ${PROJECT_BINARY_DIR}/python/${f})
endforeach()

# EXCLUDE_FROM_ALL: a plain `cmake --install` (the C++ package) leaves the
# module out; scikit-build-core installs this component into the wheel,
# beside the Python sources it takes from the tree (pyproject.toml).
install(TARGETS layout_embedding_core LIBRARY DESTINATION layout_embedding COMPONENT python EXCLUDE_FROM_ALL)
