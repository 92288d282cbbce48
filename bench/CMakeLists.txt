# Benchmarks are not tests: build with the target `rovis_bench`, run build/bench/rovis_bench.
find_package(benchmark REQUIRED)
add_executable(rovis_bench chain_benchmark.cpp)
target_link_libraries(rovis_bench PRIVATE rovis_eval benchmark::benchmark)

add_executable(rovis_control_bench control_benchmark.cpp)
target_link_libraries(rovis_control_bench PRIVATE rovis_eval rovis_control benchmark::benchmark)

# Not a benchmark: the study behind the controller's sampling options (docs/paper-notes.md).
add_executable(rovis_controller_study controller_study.cpp)
target_link_libraries(rovis_controller_study PRIVATE rovis_eval rovis_control)

# Not a benchmark: the best the thresholds could do per illumination band (docs/paper-notes.md).
add_executable(rovis_threshold_oracle threshold_oracle.cpp)
target_link_libraries(rovis_threshold_oracle PRIVATE rovis_eval)

# Not a benchmark: the chain on scenes drawn by VTK instead of core/sim (needs X; see the file).
if(TARGET rovis_vtk_desk)
  add_executable(rovis_vtk_scenes vtk_scenes.cpp)
  target_link_libraries(rovis_vtk_scenes PRIVATE rovis_eval rovis_vtk_desk)
endif()
