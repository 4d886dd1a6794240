# Engine core: no dependency on rendering, UI, file formats or encoders.
add_library(booming_core
  core/contact_model.cpp
  core/particles.cpp
  core/column.cpp
  core/engine.cpp
  core/verlet_backend.cpp
  core/brute_force_backend.cpp
  core/packing.cpp
  core/protocol.cpp
  core/observables.cpp
)
target_include_directories(booming_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(booming_core PUBLIC Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX booming_options)
# GCC 12 warns, with AVX-512 (-march=x86-64-v4), that Eigen's matrix kernels (the protocol's eigenvalue solve)
# read a vector uninitialised inside _mm512_extractf64x4_pd and _mm512_unpacklo_pd (maybe-uninitialized at -O3,
# uninitialized at -O2): a false positive in the intrinsics' own header, whose `__m512d __Y = __Y;` is deliberate.
# Off for that one file (which so compiles outside the unity batch).
set_source_files_properties(core/protocol.cpp PROPERTIES COMPILE_OPTIONS
                            "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>;$<$<CXX_COMPILER_ID:GNU>:-Wno-uninitialized>")

# File formats: LAMMPS data and dump files, extxyz, and the H5MD files of a run (HDF5).
add_library(booming_io
  io/lammps_data.cpp
  io/export.cpp
  io/errors.cpp
  io/h5.cpp
  io/h5md.cpp
  io/text_file.cpp
  io/json.cpp
)
target_include_directories(booming_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(nlohmann_json REQUIRED)
target_link_libraries(booming_io PUBLIC booming_core HDF5::HDF5 nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB fmt::fmt booming_options)

# Scenes: TOML files with every key typed and documented.
add_library(booming_scene
  scene/scene.cpp
  scene/assets.cpp
)
target_include_directories(booming_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Where the binary finds assets/ (scene/assets.hpp): the source tree only from inside this build tree.
target_compile_definitions(booming_scene PRIVATE BOOMING_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           BOOMING_BINARY_DIR="${PROJECT_BINARY_DIR}"
                           BOOMING_INSTALL_DATA_DIR="${CMAKE_INSTALL_DATADIR}/booming")
target_link_libraries(booming_scene PUBLIC booming_core PRIVATE tomlplusplus::tomlplusplus fmt::fmt booming_options)

# The protocol runner: scene -> engine -> observers -> files; and a live run (the explorer's engine, steered
# on a thread of its own, with the runner's stages and ramp; its mode filter from analysis).
add_library(booming_run
  run/runner.cpp
  run/progress.cpp
  run/stop_request.cpp
  run/ramp.cpp
  run/live_run.cpp
)
target_include_directories(booming_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(booming_run PUBLIC booming_scene booming_io booming_analysis PRIVATE fmt::fmt booming_options)

# Analysis: spectra (FFTW) and the bed's modes from a run's files.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
add_library(booming_analysis
  analysis/spectrum.cpp
  analysis/bed_modes.cpp
  analysis/hertz.cpp
  analysis/band_pass.cpp
  analysis/fit.cpp
  analysis/spectrum_file.cpp
)
target_include_directories(booming_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(booming_analysis PUBLIC booming_io booming_scene PRIVATE PkgConfig::FFTW3 fmt::fmt booming_options)

# Studies: a plan of points run in processes, the rules that judge them (steady, stopped, detected, agreed),
# derived again from their folders at any time.
find_package(nlohmann_json REQUIRED)
add_library(booming_study
  study/criteria.cpp
  study/repose.cpp
  study/detection.cpp
  study/ringing.cpp
  study/point_pool.cpp
  study/segment_runner.cpp
  study/study.cpp
  study/shipped.cpp
  study/report.cpp
)
target_include_directories(booming_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(booming_study PUBLIC booming_run booming_analysis PRIVATE nlohmann_json::nlohmann_json fmt::fmt booming_options)
# Under mpirun the study's segments spread over the ranks (Open MPI from Debian).
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  target_link_libraries(booming_study PRIVATE MPI::MPI_C)
  target_compile_definitions(booming_study PRIVATE BOOMING_WITH_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()

if(BOOMING_BUILD_RENDER)
  # The analysis' figures (plots drawn offscreen by the ui module).
  add_library(booming_analysis_figures analysis/figures.cpp)
  target_link_libraries(booming_analysis_figures PUBLIC booming_analysis PRIVATE booming_ui fmt::fmt booming_options)
  # The study's figures (plots drawn offscreen by the ui module).
  add_library(booming_study_figures study/figures.cpp)
  target_link_libraries(booming_study_figures PUBLIC booming_study PRIVATE booming_ui nlohmann_json::nlohmann_json fmt::fmt booming_options)
endif()

# libav's error codes in words (header only), for the two libraries that call libav: sound and render.
add_library(booming_av INTERFACE)
target_include_directories(booming_av INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/av)

# Sonification: the bed's tone at the physical scale of a grain diameter (libswresample, libavformat).
pkg_check_modules(SOUND_LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswresample)
add_library(booming_sound
  sound/sonify.cpp
  sound/dsp.cpp
)
target_include_directories(booming_sound PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(booming_sound PRIVATE PkgConfig::SOUND_LIBAV booming_av booming_options)
# The clips `booming sonify` makes of a run: the sound module over the run's analysis (sound/clips.hpp).
add_library(booming_sound_clips sound/clips.cpp)
target_link_libraries(booming_sound_clips PUBLIC booming_sound booming_study booming_analysis booming_io
                      PRIVATE fmt::fmt booming_options)
booming_unity(booming_core booming_io booming_scene booming_run booming_analysis booming_study booming_sound)
booming_cold(booming_scene booming_study booming_sound_clips)

if(BOOMING_BUILD_APP)
  find_package(CLI11 REQUIRED)
  # main.cpp dispatches to the subcommands, one file each under app/commands/.
  add_executable(booming
    app/main.cpp
    app/commands/run.cpp
    app/commands/scene.cpp
    app/commands/analyse.cpp
    app/commands/sweep.cpp
    app/commands/reproduce.cpp
    app/commands/hertz.cpp
    app/commands/sonify.cpp
    app/commands/export.cpp
    app/commands/run_data.cpp
    app/sweep_command.cpp
    app/study.cpp
  )
  # Sweeps spread their points over MPI ranks when launched by mpirun (Open MPI from Debian).
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    target_link_libraries(booming PRIVATE MPI::MPI_C)
    target_compile_definitions(booming PRIVATE BOOMING_WITH_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  endif()
  if(BOOMING_BUILD_RENDER)
    target_sources(booming PRIVATE app/commands/render.cpp app/commands/explore.cpp)
    target_link_libraries(booming PRIVATE booming_explore booming_render booming_ui booming_sound booming_analysis_figures booming_study_figures)
    target_compile_definitions(booming PRIVATE BOOMING_WITH_RENDER=1)
  endif()
  target_link_libraries(booming PRIVATE nlohmann_json::nlohmann_json booming_study booming_sound booming_sound_clips booming_analysis booming_run booming_core booming_io CLI11::CLI11 fmt::fmt booming_options)
  set_target_properties(booming PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  booming_unity(booming)
  booming_cold(booming)
  if(BOOMING_BUILD_RENDER)
    booming_cold(booming_analysis_figures booming_study_figures)
  endif()
endif()
