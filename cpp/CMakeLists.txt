add_library(vibrodrill_core STATIC
  src/fields.cpp
  src/params.cpp
  src/options.cpp
  src/model.cpp
  src/integrator.cpp
  src/stepper.cpp
  src/stepper_cvode.cpp
  src/stepper_erk.cpp
  src/fast_kernels.cpp
  src/analysis.cpp)
target_include_directories(vibrodrill_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vibrodrill_core
  PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
target_compile_options(vibrodrill_core PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  $<$<BOOL:${VIBRODRILL_WERROR}>:-Werror>)
# The kernels under SUNDIALS must round exactly as the library's own (fast_kernels.hpp): no contraction to FMA.
set_source_files_properties(src/fast_kernels.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-ffp-contract=off>")
add_library(vibrodrill::core ALIAS vibrodrill_core)
