find_package(GTest REQUIRED)
include(GoogleTest)

set(BOOMING_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# Engine-core tests: link only the core (and the LAMMPS file reader for the cross-code test).
add_executable(booming_unit_tests
  unit/contact_model_test.cpp
  unit/neighbor_list_test.cpp
  unit/lammps_io_test.cpp
)
target_link_libraries(booming_unit_tests PRIVATE booming_core booming_io GTest::gtest_main booming_options)
target_compile_definitions(booming_unit_tests PRIVATE BOOMING_TEST_DATA="${BOOMING_TEST_DATA}")
gtest_discover_tests(booming_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(booming_physics_tests
  physics/two_body_test.cpp
  physics/energy_conservation_test.cpp
  physics/lammps_cross_code_test.cpp
)
target_link_libraries(booming_physics_tests PRIVATE booming_core booming_io GTest::gtest_main booming_options)
target_compile_definitions(booming_physics_tests PRIVATE BOOMING_TEST_DATA="${BOOMING_TEST_DATA}")
gtest_discover_tests(booming_physics_tests PROPERTIES LABELS physics DISCOVERY_TIMEOUT 60)

if(BOOMING_BUILD_APP)
  add_test(NAME cli.bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input_test.sh $<TARGET_FILE:booming>
                                      ${BOOMING_TEST_DATA})
  set_tests_properties(cli.bad_input PROPERTIES LABELS unit)
  add_test(NAME cli.lammps_roundtrip COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/lammps_roundtrip_test.sh
                                             $<TARGET_FILE:booming> ${BOOMING_TEST_DATA})
  set_tests_properties(cli.lammps_roundtrip PROPERTIES LABELS physics)
endif()
