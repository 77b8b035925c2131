set(_vibrodrill_warnings
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  $<$<BOOL:${VIBRODRILL_WERROR}>:-Werror>)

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
)
target_link_libraries(vibrodrill_core PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(vibrodrill_core PRIVATE ${_vibrodrill_warnings})
add_library(vibrodrill::core ALIAS vibrodrill_core)
