# Google Benchmark suite: build/bench/hrimpact_bench (`make bench` runs it).
find_package(benchmark REQUIRED)
add_executable(hrimpact_bench hrimpact_bench.cpp)
# Next to its sources' build folder (not bin/), as `make bench` expects.
set_target_properties(hrimpact_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(hrimpact_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hrimpact_bench PRIVATE hrimpact benchmark::benchmark)
