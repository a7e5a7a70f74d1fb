cmake_minimum_required(VERSION 3.25)
project(remora VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# bench/vectorisation_report.sh recompiles the hot files from these commands.
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
option(REMORA_WERROR "Treat compiler warnings as errors" OFF)
# On by default: runs are built where they run, and the pair loops gain about 20% from the
# machine's full vector width (results/bench.md). Turn off for a cluster of mixed CPUs.
option(REMORA_NATIVE "Tune for the building machine (-march=native)" ON)
option(REMORA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(REMORA_FUZZ "Build the libFuzzer targets in fuzz/ (Clang only)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# GCC 12 raises a false -Wrestrict inside libstdc++'s std::string at -O2 and above
# (GCC bug 105329); it names no project code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
# remora never relies on floating-point traps; without them GCC may if-convert the
# branch-free minimum image and vectorise the distance loops (no change to results).
add_compile_options(-fno-trapping-math)
if(REMORA_WERROR)
  add_compile_options(-Werror)
endif()
if(REMORA_NATIVE)
  # No fused multiply-add contraction: fma(a, b, c) rounds once where a * b + c rounds twice,
  # so the two sides of a pair would differ in their last bits and F_ij = -F_ji, which keeps
  # momentum conserved to round-off, would no longer hold bit for bit (test_pair_symmetry).
  add_compile_options(-march=native -ffp-contract=off)
endif()
# Every undefined-behaviour report is fatal, so a sanitized test run fails on the first one.
if(REMORA_SANITIZE)
  set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${sanitizers})
  add_link_options(${sanitizers})
  # The instrumentation makes GCC 12 see maybe-uninitialised members in libstdc++'s
  # std::function inside std::regex, which it does not see otherwise; no project code.
  add_compile_options(-Wno-maybe-uninitialized)
endif()

# The fuzz build instruments everything for libFuzzer's coverage and for ASan and UBSan.
if(REMORA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "REMORA_FUZZ needs Clang (CMAKE_CXX_COMPILER=clang++)")
  endif()
  set(fuzz_sanitizers -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_compile_options(${fuzz_sanitizers})
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(valijson REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
# FFTW3 ships no CMake package on Debian; its header and library are in the default paths.
find_path(FFTW3_INCLUDE_DIR fftw3.h REQUIRED)
find_library(FFTW3_LIBRARY fftw3 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

# The solver version: git describe plus a hash of the sources, so that results are keyed to
# the code that made them.
include(cmake/version.cmake)

add_subdirectory(solver)
add_subdirectory(campaign)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
if(REMORA_FUZZ)
  add_subdirectory(fuzz)
endif()
