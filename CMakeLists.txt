cmake_minimum_required(VERSION 3.25)
project(PositionerStudio VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(POSITIONER_BUILD_TESTS "Build the QtTest suite" ON)
option(POSITIONER_WERROR "Treat warnings in project code as errors" ON)
option(POSITIONER_FUZZ "Build the libFuzzer targets of fuzz/ (clang only)" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets SerialPort Test PrintSupport Svg)
find_package(QCustomPlotQt6 REQUIRED)
qt_standard_project_setup()

# Warnings for our own targets only (Qt and QCustomPlot headers are system includes).
add_library(positioner_warnings INTERFACE)
target_compile_options(positioner_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wconversion -Wno-sign-conversion $<$<BOOL:${POSITIONER_WERROR}>:-Werror>)

add_subdirectory(core)
add_subdirectory(devices)
add_subdirectory(plots)
add_subdirectory(app)
add_subdirectory(bench)
# What `cmake --install` and `cpack -G DEB` put on the rig's PC (docs/architecture.md,
# "Installation, packaging and versions").
include(cmake/install.cmake)

if(POSITIONER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(POSITIONER_FUZZ)
  add_subdirectory(fuzz)
endif()
