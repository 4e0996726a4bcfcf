cmake_minimum_required(VERSION 3.22)
project(sweep VERSION 0.1.0 LANGUAGES CXX)

# Release by default: a study is thousands of long runs.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SWEEP_NATIVE "Tune for this machine's CPU (-march=native); the default build runs on any x86-64" OFF)
option(SWEEP_AVX2_ONLY "Leave the AVX-512 clone of the vectorized loops out (to measure AVX2 code on an AVX-512 machine)" OFF)
option(SWEEP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SWEEP_MPI "Run studies on MPI ranks (mpirun/srun) when MPI is found" ON)

add_compile_options(-Wall -Wextra)
if(SWEEP_NATIVE)
  add_compile_options(-march=native)
  add_compile_definitions(SWEEP_NATIVE_BUILD)  # named in the kernel variant (kernel_variant.hpp)
endif()
if(SWEEP_AVX2_ONLY)
  add_compile_definitions(SWEEP_WITHOUT_AVX512_CLONE)  # engine/src/kernel_clones.hpp
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# Optional: without MPI, `sweep run` under mpirun says how to get it (orchestrator/).
if(SWEEP_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, not the deprecated C++ bindings
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  message(STATUS "MPI found: `mpirun -np K sweep run STUDY.json` runs on K - 1 worker ranks")
elseif(SWEEP_MPI)
  message(STATUS "MPI not found (apt-get install libopenmpi-dev openmpi-bin): sweep run uses threads only")
else()
  message(STATUS "MPI off (SWEEP_MPI=OFF): sweep run uses threads only")
endif()

add_subdirectory(engine)
add_subdirectory(orchestrator)
add_subdirectory(results)
add_subdirectory(apps)
add_subdirectory(benchmarks)
add_subdirectory(python)

# Without GoogleTest (libgtest-dev) only `sweep` itself is built: the README's first command.
if(SWEEP_BUILD_TESTS)
  find_package(GTest)
  if(GTest_FOUND)
    enable_testing()
    add_subdirectory(tests)
  else()
    message(STATUS "GoogleTest not found (apt-get install libgtest-dev): the tests are not built")
  endif()
endif()
