# Installs the build tree into a fresh prefix, then configures, builds and
# runs the project in downstream/ against it (find_package only, no path
# into this repository). Run by ctest as
#   cmake -DBUILD_DIR=... -DWORK_DIR=... -DGENERATOR=... -DCXX_COMPILER=...
#         -DBUILD_TYPE=... -DCXX_FLAGS=... -DLINK_FLAGS=... -P install_test.cmake
# CXX_FLAGS and LINK_FLAGS carry the sanitizer options of a sanitizer build:
# the installed static libraries need the sanitizer runtime at link time.
cmake_minimum_required(VERSION 3.20)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "install test: '${command}' failed (${status})")
  endif()
endfunction()

set(prefix "${WORK_DIR}/prefix")
set(downstream_build "${WORK_DIR}/downstream")
file(REMOVE_RECURSE "${WORK_DIR}")

run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
run(${CMAKE_COMMAND} -S "${CMAKE_CURRENT_LIST_DIR}/downstream" -B "${downstream_build}" -G "${GENERATOR}"
    "-DCMAKE_PREFIX_PATH=${prefix}"
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
    "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}"
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${LINK_FLAGS}")
run(${CMAKE_COMMAND} --build "${downstream_build}")
run("${downstream_build}/downstream")
