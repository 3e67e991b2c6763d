# dpwsweep: parameter sweeps of Q-learning with double progressive widening.
cmake_minimum_required(VERSION 3.22)
project(dpwsweep VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DPW_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(DPW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DPW_BUILD_TESTS "Build the gtest suite" ON)
option(DPW_HEAVY_TESTS "Build the heavy tests too (namespace hosts, lossy links, many workers, browser, Slurm, Python)" ON)
option(DPW_BUILD_BENCH "Build the benchmark programs" ON)
option(DPW_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; scripts/fuzz.sh)" OFF)

# Warnings for our own targets only (generated DDS code is compiled with the same flags
# and is warning-clean). No -ffast-math anywhere: curves must be bit-identical (docs/design.md §6).
add_compile_options(-Wall -Wextra -ffp-contract=off)
if(DPW_WERROR)
  add_compile_options(-Werror)
endif()
if(DPW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # GCC 12 reports false maybe-uninitialized warnings in std::variant under ASan.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

# dpw_cold_sources(FILES...): code off every hot path (the commands' parsing, printing and
# orchestration, the analysis of finished DBs). Under the sanitizers it is compiled
# unoptimised, in half the time of -O1 with ASan; the code a sweep runs (learner, envs,
# store, DDS edges, runner) keeps the build's level, and with it the suite's speed.
function(dpw_cold_sources)
  if(DPW_SANITIZE)
    set_source_files_properties(${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                                PROPERTIES COMPILE_OPTIONS -O0)
  endif()
endfunction()

if(DPW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DPW_FUZZ=ON needs clang (CC=clang CXX=clang++)")
  endif()
  # Coverage instrumentation and sanitizers everywhere; the fuzz targets add libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- dependencies (Debian 12 packages; scripts/install-deps.sh installs them) ---
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# Chart.js (Debian libjs-chart.js), embedded in dpw-coordinator for the dashboard.
set(DPW_CHARTJS "/usr/share/javascript/chart.js/chart.min.js" CACHE FILEPATH
    "Chart.js (UMD build) embedded in the dashboard")

add_subdirectory(common)
add_subdirectory(idl)
add_subdirectory(envs)
add_subdirectory(worker)
add_subdirectory(coordinator)

if(DPW_BUILD_BENCH)
  find_package(benchmark QUIET)
  add_subdirectory(bench)
endif()

if(DPW_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(DPW_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
