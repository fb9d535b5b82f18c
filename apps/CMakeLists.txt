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
