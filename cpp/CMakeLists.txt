add_library(vibrodrill_core STATIC
  src/params.cpp
  src/model.cpp
  src/integrator.cpp
  src/stepper.cpp
  src/stepper_cvode.cpp
  src/stepper_erk.cpp
  src/analysis.cpp)
target_include_directories(vibrodrill_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vibrodrill_core
  PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
target_compile_options(vibrodrill_core PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  $<$<BOOL:${VIBRODRILL_WERROR}>:-Werror>)
add_library(vibrodrill::core ALIAS vibrodrill_core)
