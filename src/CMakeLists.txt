# Engine core: no dependency on rendering, UI, file formats or encoders.
add_library(booming_core
  core/contact_model.cpp
  core/particles.cpp
  core/engine.cpp
  core/verlet_backend.cpp
  core/brute_force_backend.cpp
  core/packing.cpp
)
target_include_directories(booming_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(booming_core PUBLIC Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX booming_options)

# File formats (LAMMPS data and dump files).
add_library(booming_io
  io/lammps_data.cpp
)
target_include_directories(booming_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(booming_io PUBLIC booming_core PRIVATE ZLIB::ZLIB booming_options)

if(BOOMING_BUILD_APP)
  find_package(CLI11 REQUIRED)
  find_package(fmt REQUIRED)
  add_executable(booming
    app/main.cpp
    app/progress.cpp
  )
  target_link_libraries(booming PRIVATE booming_core booming_io CLI11::CLI11 fmt::fmt booming_options)
  set_target_properties(booming PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
