# graspga: a vision-driven grasp planner (C++17).
# C is enabled on purpose: Debian's PCL config pulls in VTK, which asks for MPI's C bindings.
cmake_minimum_required(VERSION 3.16)
project(graspga VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Portable optimisation only: -march=native widens Eigen's alignment and then differs from
# Debian's PCL build, which crashes in free(). Keep -O2.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Position-independent code everywhere: the Python module links the static libraries.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
option(GRASPGA_PYTHON "Build the Python module (pybind11)" ON)
option(GRASPGA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GRASPGA_BUILD_BENCH "Build the Google Benchmark targets" ON)
# libFuzzer programs of the loaders (tests/fuzz): needs clang; the libraries are built with
# coverage instrumentation (-fsanitize=fuzzer-no-link), see scripts/sanitize.sh.
option(GRASPGA_FUZZ "Build the libFuzzer harnesses (clang)" OFF)
if(GRASPGA_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Only the PCL components the code uses: fewer headers, less to link, fewer libraries for
# the loader at every start (not io: PCD files are read and written by the project, the
# compressed ones with liblzf; not features and segmentation: the few classes used from
# them are compiled in perception/src/pcl_instances.cpp, from PCL's headers).
find_package(PCL 1.12 REQUIRED COMPONENTS common kdtree search filters sample_consensus surface)
set(GRASPGA_PCL_LIBRARIES pcl_common pcl_kdtree pcl_search pcl_filters pcl_sample_consensus pcl_surface)
find_package(liblzf REQUIRED CONFIG)
# OpenCV for image matrices and drawing; its imgcodecs only for the experiments program
# (bench/): the library reads and writes images through the codec libraries themselves.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PNG REQUIRED)
find_package(TIFF REQUIRED)
find_package(JPEG REQUIRED)
find_package(OpenEXR 3 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

add_subdirectory(core)
add_subdirectory(perception)
add_subdirectory(reconstruction)
add_subdirectory(planner)
add_subdirectory(pipeline)
add_subdirectory(evaluation)
add_subdirectory(apps)

if(GRASPGA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRASPGA_PYTHON)
  add_subdirectory(python)
endif()
if(GRASPGA_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench targets skipped")
  endif()
endif()
