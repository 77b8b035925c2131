find_package(benchmark CONFIG REQUIRED)
add_executable(vibrodrill_bench bench_core.cpp)
target_include_directories(vibrodrill_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(vibrodrill_bench PRIVATE vibrodrill_core benchmark::benchmark)
