cmake_minimum_required(VERSION 3.25)
project(booming VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5 probes with a C compiler

# Release by default: the engine is the product and its speed is a goal.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)

option(BOOMING_BUILD_APP "Build the booming command-line program" ON)
option(BOOMING_BUILD_RENDER "Build the OSMesa renderer and the video encoder" ON)
option(BOOMING_BUILD_TESTS "Build the GoogleTest suites" ON)
option(BOOMING_BUILD_BENCH "Build the benchmark drivers in bench/" ON)
# Instruction set the binaries require. x86-64-v3 = AVX2 + FMA + BMI2 (every x86-64 CPU since ~2015);
# x86-64-v4 adds AVX-512; "native" tunes for the build machine. See docs/build.md for the measurements.
# "auto" (the default) is x86-64-v4 (AVX-512) when the building machine has it and x86-64-v3 otherwise, as
# GROMACS picks its SIMD level from the build host: the engine is 6% faster on one core with AVX-512 on this
# project's machines and its results are the same to the bit (docs/performance.md). Binaries built so need a
# CPU like the building one's; for a binary to copy elsewhere, or to run under valgrind (which has no AVX-512),
# configure with -DBOOMING_ARCH=x86-64-v3.
set(BOOMING_ARCH "auto" CACHE STRING "Value of -march for all targets (auto, x86-64, x86-64-v3, x86-64-v4, native)")
if(BOOMING_ARCH STREQUAL "auto")
  set(booming_arch_probe "${CMAKE_BINARY_DIR}/arch_probe.cpp")
  file(WRITE "${booming_arch_probe}" [=[
int main() {
  __builtin_cpu_init();
  const bool v4 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                  __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                  __builtin_cpu_supports("avx512vl");
  const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2");
  return v4 ? 4 : (v3 ? 3 : 1);
}
]=])
  try_run(booming_arch_level booming_arch_compiled "${CMAKE_BINARY_DIR}/arch_probe" "${booming_arch_probe}")
  if(NOT booming_arch_compiled OR NOT booming_arch_level MATCHES "^[134]$")
    # The probe could not be built or run (cross-compiling, flags that need a runtime it lacks): the
    # portable default of before.
    set(booming_march "x86-64-v3")
    message(WARNING "booming: could not probe this machine's CPU; -march=x86-64-v3 (set BOOMING_ARCH to choose)")
  elseif(booming_arch_level EQUAL 4)
    set(booming_march "x86-64-v4")
  elseif(booming_arch_level EQUAL 3)
    set(booming_march "x86-64-v3")
  else()
    set(booming_march "x86-64")
  endif()
  message(STATUS "booming: -march=${booming_march} (BOOMING_ARCH=auto, from this machine's CPU)")
else()
  set(booming_march "${BOOMING_ARCH}")
endif()
set(BOOMING_SANITIZE "" CACHE STRING "Sanitizers for a checking build, e.g. address,undefined")
# CI builds with warnings as errors (scripts/test), so a new warning fails there rather than piling up.
option(BOOMING_WERROR "Treat compiler warnings as errors" OFF)

# Unity builds: the libraries and the program compile as a few translation units each, so that the headers they
# share (CLI11, nlohmann-json, toml++, fmt, Eigen) are parsed and their inline code generated once per unit instead
# of once per file: the program builds in 40% of the CPU time (docs/build.md). The engine's and the renderer's
# speed was measured again built so (docs/performance.md).
option(BOOMING_UNITY_BUILD "Build the libraries and the program as unity builds" ON)
function(booming_unity)
  if(BOOMING_UNITY_BUILD)
    set_target_properties(${ARGN} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()

# Cold code at -O1: the command line, the study's orchestration and report, scene parsing, the figures and the
# sound clips' assembly run for milliseconds of a job that the engine, the observers, the readers and the
# renderer (all at the build type's -O3) spend minutes in. -O1 compiles these units in ~28% less CPU time
# (docs/build.md). GCC contracts a * b + c into an FMA from -O2 on (also in ISO C++), not at -O1: the cold code's
# last bits can differ from an -O3 build's (the study's report came out byte-identical; the engine's results in the
# program are the same bits as before: a run's state.h5 h5diff-identical). Release builds only: the sanitizer build
# (RelWithDebInfo) keeps its -O2, where GCC 12's std::regex gives false maybe-uninitialized warnings at -O1 under ASan.
option(BOOMING_COLD_O1 "Compile the cold targets (app, study, scene, figures, clips) at -O1 in Release builds" ON)
function(booming_cold)
  if(BOOMING_COLD_O1)
    foreach(target ${ARGN})
      target_compile_options(${target} PRIVATE $<$<CONFIG:Release,MinSizeRel>:-O1>)
    endforeach()
  endif()
endfunction()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(ZLIB REQUIRED)
find_package(fmt REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)

# Warnings and code-generation flags, attached target by target (no global flags).
add_library(booming_options INTERFACE)
# -fno-math-errno and -fno-trapping-math let sqrt and selects around divisions vectorise (results are
# unchanged: they only drop errno and FP-exception side effects); no -ffast-math, so
# results stay bit-reproducible and comparable with LAMMPS to round-off.
target_compile_options(booming_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion-null
                                                 -march=${booming_march} -fno-math-errno -fno-trapping-math)
if(BOOMING_WERROR)
  target_compile_options(booming_options INTERFACE -Werror)
endif()
if(BOOMING_SANITIZE)
  target_compile_options(booming_options INTERFACE -fsanitize=${BOOMING_SANITIZE} -fno-omit-frame-pointer
                                                   -fno-sanitize-recover=all)
  target_link_options(booming_options INTERFACE -fsanitize=${BOOMING_SANITIZE})
endif()

if(BOOMING_BUILD_RENDER)
  add_subdirectory(render)
  add_subdirectory(ui)
endif()
add_subdirectory(src)
if(BOOMING_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# cmake --install build --prefix P: P/bin/booming and the assets it reads (scenes, prepared states, demo
# scripts) in P/share/booming, where the installed binary looks for them (src/scene/assets.hpp).
if(BOOMING_BUILD_APP)
  install(TARGETS booming RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/booming)

if(BOOMING_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
