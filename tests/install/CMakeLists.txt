# The installed package, used as another project would: install the libraries,
# then configure, build and run downstream/ against the installed tree only.
set(LE_DOWNSTREAM_CXX_FLAGS "")
set(LE_DOWNSTREAM_LINK_FLAGS "")
if(LE_SANITIZE)
  # The installed static libraries were compiled with the sanitizers, so the
  # program that links them needs the sanitizer runtime too.
  set(LE_DOWNSTREAM_CXX_FLAGS "-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined")
  set(LE_DOWNSTREAM_LINK_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME "install: a downstream project builds and runs against find_package(layout_embedding)"
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 -DCXX_FLAGS=${LE_DOWNSTREAM_CXX_FLAGS}
                 -DLINK_FLAGS=${LE_DOWNSTREAM_LINK_FLAGS}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
