find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.11 CONFIG REQUIRED)

pybind11_add_module(_core
  module.cpp
  bind_errors.cpp
  bind_fields.cpp
  bind_params.cpp
  bind_solution.cpp
  bind_analysis.cpp)
target_link_libraries(_core PRIVATE vibrodrill_core)
# The version CMake read from python/vibrodrill/_version.py, so a test can see both agree.
target_compile_definitions(_core PRIVATE VIBRODRILL_VERSION="${PROJECT_VERSION}")
target_compile_options(_core PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>
  $<$<BOOL:${VIBRODRILL_WERROR}>:-Werror>)
install(TARGETS _core LIBRARY DESTINATION vibrodrill)
