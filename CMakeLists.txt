cmake_minimum_required(VERSION 3.20)
# The one version lives in the Python package (python/vibrodrill/_version.py); the wheel's metadata reads it too.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/python/vibrodrill/_version.py" _vibrodrill_version REGEX "^__version__ = ")
string(REGEX REPLACE "^__version__ = \"([0-9]+(\\.[0-9]+)*)\".*$" "\\1" _vibrodrill_version "${_vibrodrill_version}")
project(vibrodrill VERSION ${_vibrodrill_version} LANGUAGES CXX)

# One project, two entry points: a wheel through scikit-build-core (SKBUILD) and a plain CMake dev tree.
if(SKBUILD)
  set(_dev_default OFF)
else()
  set(_dev_default ON)
endif()
option(VIBRODRILL_BUILD_TESTS "Build the C++ tests (GoogleTest, CTest)" ${_dev_default})
option(VIBRODRILL_BUILD_BENCH "Build the C++ benchmarks (Google Benchmark)" ${_dev_default})
option(VIBRODRILL_BUILD_PYTHON "Build the Python extension" ${SKBUILD})
option(VIBRODRILL_WERROR "Treat warnings as errors" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode arkode nvecserial sunmatrixdense sunlinsoldense)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(cpp)

if(VIBRODRILL_BUILD_PYTHON)
  add_subdirectory(python/bindings)
endif()

if(VIBRODRILL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()

if(VIBRODRILL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
