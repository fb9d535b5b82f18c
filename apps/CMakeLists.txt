# The front ends. io/ is the library they share (writers, renderers, plots,
# reports, the command line); every other folder is one app, or a family of
# apps, with what only it uses. Binaries go to bin/ under the build tree.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_subdirectory(io)
add_subdirectory(jitter)
add_subdirectory(collection)
add_subdirectory(embed)
add_subdirectory(quadmesh)
add_subdirectory(crossparam)
add_subdirectory(bench)

# The Python module, when nanobind is installed for the configured Python
# (scripts/run-tests.sh makes such a virtual environment).
find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  execute_process(COMMAND ${Python_EXECUTABLE} -m nanobind --cmake_dir
                  OUTPUT_VARIABLE nanobind_ROOT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
option(LE_PYTHON "Build the Python module (needs nanobind)" ON)
if(LE_PYTHON AND nanobind_ROOT)
  find_package(nanobind CONFIG REQUIRED)
  add_subdirectory(python)
elseif(LE_PYTHON)
  message(STATUS "Python module not built: no nanobind for ${Python_EXECUTABLE}")
endif()
