# Benchmarks are not tests: build with the target `rovis_bench`, run build/bench/rovis_bench.
find_package(benchmark REQUIRED)
add_executable(rovis_bench chain_benchmark.cpp)
target_link_libraries(rovis_bench PRIVATE rovis_eval benchmark::benchmark)

add_executable(rovis_control_bench control_benchmark.cpp)
target_link_libraries(rovis_control_bench PRIVATE rovis_eval rovis_control benchmark::benchmark)
