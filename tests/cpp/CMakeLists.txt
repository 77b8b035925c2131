find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

add_executable(vibrodrill_tests test_model.cpp test_integrator.cpp test_analysis.cpp test_methods.cpp
  test_order.cpp test_lyapunov.cpp test_event_reintegration.cpp test_samples.cpp test_adversarial.cpp
  test_tables.cpp)
target_include_directories(vibrodrill_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/cpp/src)
target_link_libraries(vibrodrill_tests PRIVATE vibrodrill_core GTest::gtest_main)
if(TARGET vibrodrill_fast_kernels)  # the kernels against the library's own, where they are built
  target_sources(vibrodrill_tests PRIVATE test_kernels.cpp)
  target_link_libraries(vibrodrill_tests PRIVATE vibrodrill_fast_kernels
    SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
endif()
target_compile_options(vibrodrill_tests PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>
  $<$<BOOL:${VIBRODRILL_WERROR}>:-Werror>)
gtest_discover_tests(vibrodrill_tests DISCOVERY_TIMEOUT 60)
