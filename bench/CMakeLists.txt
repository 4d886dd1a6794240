add_executable(chute_bench chute_bench.cpp)
target_link_libraries(chute_bench PRIVATE booming_core booming_io booming_options)
set_target_properties(chute_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# libFuzzer harnesses (clang only; bench/fuzz.sh configures a separate build with them).
option(BOOMING_BUILD_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)
if(BOOMING_BUILD_FUZZ)
  foreach(harness fuzz_scene fuzz_lammps_data)
    add_executable(${harness} fuzz/${harness}.cpp)
    target_link_libraries(${harness} PRIVATE booming_scene booming_io booming_options)
    target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${harness} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  endforeach()
endif()
