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

# Which SUNDIALS. Debian's own is compiled at -O0 (docs/upstream/debian-sundials-O0.md); scripts/build_sundials.sh
# builds Debian's source package of the installed version as Debian meant it (-O2) into a cache folder, once.
#   auto           that build when it is there, else the system's (the default; configure says which)
#   debian-source  that build, made now if it is not there; an error if it cannot be
#   system         find_package's own search (SUNDIALS_DIR, if given, names another installation)
set(VIBRODRILL_SUNDIALS "auto" CACHE STRING "Which SUNDIALS to link: auto, debian-source or system")
set_property(CACHE VIBRODRILL_SUNDIALS PROPERTY STRINGS auto debian-source system)
if(NOT VIBRODRILL_SUNDIALS MATCHES "^(auto|debian-source|system)$")
  message(FATAL_ERROR "VIBRODRILL_SUNDIALS is '${VIBRODRILL_SUNDIALS}': must be auto, debian-source or system")
endif()
set(_sundials_opt "")
if(NOT VIBRODRILL_SUNDIALS STREQUAL "system")
  set(_sundials_script_args --prefix)
  if(VIBRODRILL_SUNDIALS STREQUAL "debian-source")
    set(_sundials_script_args "")
    message(STATUS "SUNDIALS: building Debian's source package at -O2 if not cached (scripts/build_sundials.sh)")
  endif()
  execute_process(COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/scripts/build_sundials.sh" ${_sundials_script_args}
                  OUTPUT_VARIABLE _sundials_out ERROR_VARIABLE _sundials_err RESULT_VARIABLE _sundials_rc
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(REGEX REPLACE "^.*\n" "" _sundials_prefix "${_sundials_out}")  # the script's last line
  if(_sundials_rc EQUAL 0 AND EXISTS "${_sundials_prefix}/vibrodrill-build.txt")
    set(_sundials_opt "${_sundials_prefix}")
  elseif(VIBRODRILL_SUNDIALS STREQUAL "debian-source")
    message(FATAL_ERROR "VIBRODRILL_SUNDIALS=debian-source, and the build failed:\n${_sundials_err}")
  endif()
endif()
if(_sundials_opt)
  set(SUNDIALS_DIR "${_sundials_opt}/lib/cmake/sundials" CACHE PATH "SUNDIALS' CMake package folder" FORCE)
elseif(SUNDIALS_DIR MATCHES "/vibrodrill/sundials-[^/]*/lib/cmake/sundials$")
  unset(SUNDIALS_DIR CACHE)  # the cached build an earlier configure chose: search the system's now
endif()
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode arkode nvecserial sunmatrixdense sunlinsoldense)
if(_sundials_opt)
  file(STRINGS "${_sundials_opt}/vibrodrill-build.txt" _sundials_stamp LIMIT_COUNT 2)
  list(JOIN _sundials_stamp "; " _sundials_stamp)
  message(STATUS "SUNDIALS: ${_sundials_stamp}; from ${_sundials_opt}")
  # The installed extension must load this build, not the system's library of the same soname.
  set(CMAKE_INSTALL_RPATH "${_sundials_opt}/lib")
elseif(VIBRODRILL_SUNDIALS STREQUAL "auto")
  message(STATUS "SUNDIALS: the system's ${SUNDIALS_VERSION} (${SUNDIALS_DIR}); Debian's is compiled at -O0: "
                 "bash scripts/build_sundials.sh builds it as Debian meant (-O2), and a new configure uses it")
else()
  message(STATUS "SUNDIALS: ${SUNDIALS_VERSION} from ${SUNDIALS_DIR} (VIBRODRILL_SUNDIALS=system)")
endif()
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
