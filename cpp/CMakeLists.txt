# The optimised SUNDIALS kernels (src/sundials/fast_kernels.hpp) reproduce SUNDIALS 6.4's internals, so they are on
# by default only when the SUNDIALS found is 6.4.x; any other version builds and runs with the library's own kernels.
if(SUNDIALS_VERSION VERSION_GREATER_EQUAL 6.4 AND SUNDIALS_VERSION VERSION_LESS 6.5)
  set(_fast_kernels_default ON)
else()
  set(_fast_kernels_default OFF)
endif()
option(VIBRODRILL_FAST_KERNELS
  "Optimised SUNDIALS 6.4 vector, dense-matrix and dense-LU kernels, bitwise the library's (SUNDIALS 6.4.x only)"
  ${_fast_kernels_default})

set(_vibrodrill_warnings
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  $<$<BOOL:${VIBRODRILL_WERROR}>:-Werror>)

if(VIBRODRILL_FAST_KERNELS)
  add_library(vibrodrill_fast_kernels STATIC src/sundials/fast_kernels.cpp)
  target_include_directories(vibrodrill_fast_kernels PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(vibrodrill_fast_kernels
    PUBLIC SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
  # The kernels must round exactly as the library's own: no contraction to FMA.
  target_compile_options(vibrodrill_fast_kernels PRIVATE ${_vibrodrill_warnings}
    $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-ffp-contract=off>)
endif()

add_library(vibrodrill_core STATIC
  src/fields.cpp
  src/params.cpp
  src/options.cpp
  src/model.cpp
  src/solution.cpp
  src/analysis.cpp
  src/hybrid/run.cpp
  src/hybrid/callbacks.cpp
  src/hybrid/events.cpp
  src/hybrid/saltation.cpp
  src/hybrid/lyapunov.cpp
  src/hybrid/recorder.cpp
  src/steppers/stepper.cpp
  src/steppers/cvode.cpp
  src/steppers/erk.cpp
  src/sundials/library.cpp)
target_include_directories(vibrodrill_core
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vibrodrill_core
  PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
          $<TARGET_NAME_IF_EXISTS:vibrodrill_fast_kernels>)
# sundials/library.cpp is the one place that installs the kernels, when they are built.
target_compile_definitions(vibrodrill_core PRIVATE VIBRODRILL_FAST_KERNELS=$<BOOL:${VIBRODRILL_FAST_KERNELS}>)
target_link_libraries(vibrodrill_core PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(vibrodrill_core PRIVATE ${_vibrodrill_warnings})
add_library(vibrodrill::core ALIAS vibrodrill_core)
