cmake_minimum_required(VERSION 3.25)
# C is enabled because Debian's VTK config (pulled in by PCL) needs MPI::MPI_C (LIBRARY_NOTES).
project(HarnessTwin VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TWIN_BUILD_TESTS "Build the GTest suite" ON)
option(TWIN_BUILD_BENCHMARKS "Build the benchmarks (need PCL)" ON)

# Never tune for the build CPU (no native -march): Debian's PCL is built for baseline x86-64 and mixed SIMD flags crash it.
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)

include(cmake/TwinModule.cmake)

add_subdirectory(twin/core)
add_subdirectory(reconstruction)
add_subdirectory(collision)
add_subdirectory(sim)
add_subdirectory(twin/app)

if(TWIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TWIN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(tools)
add_subdirectory(fuzz)
