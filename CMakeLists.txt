cmake_minimum_required(VERSION 3.22)
project(rovis_desk VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(ROVIS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ROVIS_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

# Only the OpenCV modules the core needs: highgui (built against Qt5 on Debian) is never linked.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

add_subdirectory(core)
add_subdirectory(app)

if(ROVIS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROVIS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
