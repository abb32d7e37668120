cmake_minimum_required(VERSION 3.20)
project(gouge VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(GOUGE_WERROR "Treat warnings as errors" OFF)
# scripts/sanitize.sh: AddressSanitizer + UndefinedBehaviorSanitizer on everything, and the
# libFuzzer targets (clang), with coverage instrumentation of the libraries they call.
option(GOUGE_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(GOUGE_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(GOUGE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GOUGE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GOUGE_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
option(GOUGE_TESTS "Build the tests" ON)
add_compile_options(-Wall -Wextra -Wpedantic)
if(GOUGE_WERROR)
  add_compile_options(-Werror)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(SUNDIALS REQUIRED)
# CMake's own finder: pkg-config may point at the parallel HDF5 pulled in by SUNDIALS.
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
# Optional: DEM sweeps over MPI ranks (`gouge sweep --mpi`); without it, local processes only.
option(GOUGE_MPI "Build `gouge sweep --mpi` when MPI is found" ON)
if(GOUGE_MPI)
  find_package(MPI COMPONENTS C)
endif()

# The Python module (coupling/python, docs/python.md), built for Debian's /usr/bin/python3: the
# libraries are then position-independent so that the module can link them.
option(GOUGE_PYTHON "Build the Python module when pybind11 is found" ON)
if(GOUGE_PYTHON)
  set(PYBIND11_FINDPYTHON ON)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the interpreter the Python module is built for")
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  endif()
endif()

execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE GOUGE_GIT_HASH OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GOUGE_GIT_HASH)
  set(GOUGE_GIT_HASH "unknown")
endif()

add_library(gouge_common INTERFACE)
target_include_directories(gouge_common INTERFACE ${CMAKE_SOURCE_DIR})

add_subdirectory(dem)
add_subdirectory(continuum)
add_subdirectory(coupling)

if(GOUGE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
