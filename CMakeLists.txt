cmake_minimum_required(VERSION 3.20)
# Debian's VTK config needs the C language (its MPI target).
project(layout_embedding VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(LE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
# CGAL ships its own FindOpenMesh; we want OpenMesh's own config.
find_package(OpenMesh REQUIRED CONFIG)
# RenderingCore/OpenGL2/UI: the offscreen renderer of apps/io (render_png).
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage RenderingFreeType
                                     RenderingCore RenderingOpenGL2 RenderingUI)
# display_available() asks Xlib directly whether a display can be opened.
find_package(X11 REQUIRED)
find_package(TinyGLTF REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(Threads REQUIRED)

add_compile_definitions(LE_VERSION="${PROJECT_VERSION}")

# Lower layers first; each may use only those above it in this list
# (docs/DESIGN.md has the map).
add_subdirectory(libembed)
add_subdirectory(libquad)
add_subdirectory(libmap)
add_subdirectory(apps)
include(cmake/install.cmake)

option(LE_BUILD_TESTS "Build the Catch2 test suite" ON)
if(LE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
