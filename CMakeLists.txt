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

# The chain's loops (colour gradients, Hough votes, cover samples, the double-precision
# geometry) in AVX2 where the machine that builds the project also runs it: 10 % fewer
# instructions per stereo pair (scripts/chain_instructions.sh). Without fused multiply-adds
# (-mno-fma, also in Eigen's packets), which round differently: the chain gives the same
# results as in a baseline x86-64 build (docs/paper-notes.md, twentieth session).
option(ROVIS_X86_64_V3 "Compile for x86-64-v3 (AVX2, no FMA) when the build machine runs it" ON)
if(ROVIS_X86_64_V3 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3 -mno-fma")
  check_cxx_source_runs([[
int main() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("x86-64-v3") ? 0 : 1;
}]] ROVIS_HOST_RUNS_X86_64_V3)
  unset(CMAKE_REQUIRED_FLAGS)
  if(ROVIS_HOST_RUNS_X86_64_V3)
    add_compile_options(-march=x86-64-v3 -mno-fma)
  endif()
endif()

option(ROVIS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ROVIS_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

# Only the OpenCV modules the core needs: highgui (built against Qt5 on Debian) is never linked.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco videoio)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# The operator GUI `rovis` (ui/, app/gui/): Qt 6 widgets and a VTK 3D view. Only non-Qt VTK
# modules are asked for (Debian's VTK Qt module is built against Qt5); MPI before VTK because
# VTK's package refers to VTK::mpi.
set(ROVIS_VTK_COMPONENTS CommonCore CommonDataModel CommonMath CommonTransforms FiltersSources
    RenderingCore RenderingOpenGL2 RenderingFreeType InteractionStyle)
find_package(Qt6 6.2 QUIET COMPONENTS Widgets OpenGLWidgets LinguistTools)
find_package(MPI QUIET COMPONENTS C)
find_package(VTK 9 QUIET COMPONENTS ${ROVIS_VTK_COMPONENTS})
if(Qt6_FOUND AND VTK_FOUND)
  set(_rovis_gui_default ON)
else()
  set(_rovis_gui_default OFF)
endif()
option(ROVIS_BUILD_GUI "Build the Qt operator application rovis and its tests" ${_rovis_gui_default})
if(ROVIS_BUILD_GUI)
  find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets OpenGLWidgets LinguistTools)
  find_package(VTK 9 REQUIRED COMPONENTS ${ROVIS_VTK_COMPONENTS})
  message(STATUS "rovis GUI: Qt ${Qt6_VERSION}, VTK ${VTK_VERSION}")
else()
  message(STATUS "rovis GUI: off (needs Qt6 Widgets/OpenGLWidgets/LinguistTools and VTK 9)")
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

add_subdirectory(core)
if(ROVIS_BUILD_GUI)
  add_subdirectory(ui)
endif()
add_subdirectory(app)

# A second renderer of the simulated desk (VTK), for tests and bench/vtk_scenes.cpp.
if(ROVIS_BUILD_GUI AND (ROVIS_BUILD_TESTS OR ROVIS_BUILD_BENCHMARKS))
  add_subdirectory(tests/support/vtk_desk)
endif()
if(ROVIS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROVIS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
