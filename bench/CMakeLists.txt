add_executable(chute_bench chute_bench.cpp)
target_link_libraries(chute_bench PRIVATE booming_core booming_io booming_options)
set_target_properties(chute_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

if(BOOMING_BUILD_RENDER)
  add_executable(render_bench render_bench.cpp)
  target_link_libraries(render_bench PRIVATE booming_render booming_io booming_core booming_options)
  set_target_properties(render_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()

# libFuzzer harnesses (clang only; bench/fuzz.sh configures a separate build with them).
option(BOOMING_BUILD_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)
if(BOOMING_BUILD_FUZZ)
  foreach(harness fuzz_scene fuzz_lammps_data fuzz_h5md)
    add_executable(${harness} fuzz/${harness}.cpp)
    target_link_libraries(${harness} PRIVATE booming_scene booming_io booming_options)
    target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${harness} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  endforeach()
  if(BOOMING_BUILD_RENDER)
    # The explorer's HTTP server, fed raw requests over loopback (its sources compiled in).
    find_package(PkgConfig REQUIRED)
    find_package(nlohmann_json REQUIRED)
    pkg_check_modules(FUZZ_SDL2 REQUIRED IMPORTED_TARGET sdl2)
    pkg_check_modules(FUZZ_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
    add_executable(fuzz_explore_server fuzz/fuzz_explore_server.cpp ${PROJECT_SOURCE_DIR}/src/app/explore_server.cpp
                   ${PROJECT_SOURCE_DIR}/src/app/explore_requests.cpp ${PROJECT_SOURCE_DIR}/src/app/explore_input.cpp)
    target_include_directories(fuzz_explore_server PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(fuzz_explore_server PRIVATE booming_ui PkgConfig::FUZZ_SDL2 PkgConfig::FUZZ_HTTPLIB
                          nlohmann_json::nlohmann_json fmt::fmt booming_options)
    target_link_options(fuzz_explore_server PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_explore_server PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  endif()
endif()

add_executable(restitution_bench restitution_bench.cpp)
target_link_libraries(restitution_bench PRIVATE booming_core booming_options)
set_target_properties(restitution_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

if(BOOMING_BUILD_RENDER)
  add_executable(accuracy_chart accuracy_chart.cpp)
  target_link_libraries(accuracy_chart PRIVATE booming_ui booming_options)
  set_target_properties(accuracy_chart PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
