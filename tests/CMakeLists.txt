find_package(GTest REQUIRED)
include(GoogleTest)

set(BOOMING_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# Unit tests: the core, the file formats, scenes, analysis, sound and the study's rules (no rendering).
add_executable(booming_unit_tests
  unit/contact_model_test.cpp
  unit/neighbor_list_test.cpp
  unit/observer_test.cpp
  unit/lammps_io_test.cpp
  unit/scene_test.cpp
  unit/spectrum_test.cpp
  unit/bed_modes_test.cpp
  unit/h5md_test.cpp
  unit/damaged_file_test.cpp
  unit/sonify_test.cpp
  unit/progress_test.cpp
  unit/sound_dsp_test.cpp
  unit/hertz_test.cpp
  unit/band_pass_test.cpp
  unit/ramp_test.cpp
  unit/live_run_test.cpp
  unit/fit_test.cpp
  unit/study_test.cpp
  unit/study_quick_test.cpp
  unit/json_test.cpp
  unit/assets_test.cpp
)
target_link_libraries(booming_unit_tests PRIVATE booming_core booming_io booming_scene booming_analysis booming_sound booming_study
                                                 GTest::gtest_main
                                                 booming_options)
target_compile_definitions(booming_unit_tests PRIVATE BOOMING_TEST_DATA="${BOOMING_TEST_DATA}")
gtest_discover_tests(booming_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(booming_physics_tests
  physics/two_body_test.cpp
  physics/energy_conservation_test.cpp
  physics/lammps_cross_code_test.cpp
  physics/protocol_test.cpp
  physics/energy_audit_test.cpp
  physics/stability_extremes_test.cpp
)
target_link_libraries(booming_physics_tests PRIVATE booming_core booming_io booming_run GTest::gtest_main booming_options)
target_compile_definitions(booming_physics_tests PRIVATE BOOMING_TEST_DATA="${BOOMING_TEST_DATA}")
# Physics tests run the engine on 2 threads: PROCESSORS 2 keeps ctest -j2 from running two of them at once
# (OpenMP threads that outnumber the cores spin against each other and slow both down many times over).
gtest_discover_tests(booming_physics_tests PROPERTIES LABELS physics PROCESSORS 2 DISCOVERY_TIMEOUT 60)

if(BOOMING_BUILD_RENDER)
  add_executable(booming_render_tests render/render_test.cpp render/panel_test.cpp render/plot_layout_test.cpp)
  target_link_libraries(booming_render_tests PRIVATE booming_render booming_ui booming_analysis booming_io
                                                     GTest::gtest_main booming_options)
  target_compile_definitions(booming_render_tests PRIVATE BOOMING_TEST_DATA="${BOOMING_TEST_DATA}")
  gtest_discover_tests(booming_render_tests PROPERTIES LABELS render DISCOVERY_TIMEOUT 60)
  # The explorer (ui/explore/): the server's request checks, and its state and controls driven through a mock
  # backend and a stand-in bed (no SDL window, no browser, no engine).
  find_package(nlohmann_json REQUIRED)
  add_executable(booming_explore_tests unit/explore_requests_test.cpp unit/explorer_test.cpp)
  target_link_libraries(booming_explore_tests PRIVATE booming_explore nlohmann_json::nlohmann_json fmt::fmt
                                                      GTest::gtest_main booming_options)
  gtest_discover_tests(booming_explore_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()

if(BOOMING_BUILD_APP)
  add_test(NAME cli.bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input_test.sh $<TARGET_FILE:booming>
                                      ${BOOMING_TEST_DATA})
  set_tests_properties(cli.bad_input PROPERTIES LABELS unit)
  add_test(NAME cli.lammps_roundtrip COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/lammps_roundtrip_test.sh
                                             $<TARGET_FILE:booming> ${BOOMING_TEST_DATA})
  set_tests_properties(cli.lammps_roundtrip PROPERTIES LABELS physics PROCESSORS 2)
  add_test(NAME cli.beyond_the_paper COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/beyond_test.sh $<TARGET_FILE:booming>)
  set_tests_properties(cli.beyond_the_paper PROPERTIES LABELS physics PROCESSORS 2)
  add_test(NAME cli.watchdog COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/watchdog_test.sh $<TARGET_FILE:booming>)
  set_tests_properties(cli.watchdog PROPERTIES LABELS physics PROCESSORS 2)
  add_test(NAME cli.resume_after_kill COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_test.sh $<TARGET_FILE:booming>)
  set_tests_properties(cli.resume_after_kill PROPERTIES LABELS physics PROCESSORS 2)
  add_test(NAME cli.stop_on_signal COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/signal_test.sh $<TARGET_FILE:booming>)
  set_tests_properties(cli.stop_on_signal PROPERTIES LABELS physics)
  add_test(NAME cli.damaged_files COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/damaged_files_test.sh $<TARGET_FILE:booming>)
  set_tests_properties(cli.damaged_files PROPERTIES LABELS physics)
  add_test(NAME cli.os_errors COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/os_errors_test.sh $<TARGET_FILE:booming>)
  set_tests_properties(cli.os_errors PROPERTIES LABELS physics)
  if(BOOMING_BUILD_RENDER)
    add_test(NAME cli.teaching_demo_shows_the_mode COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/teaching_demo_test.sh
                                                          $<TARGET_FILE:booming>)
    set_tests_properties(cli.teaching_demo_shows_the_mode PROPERTIES LABELS physics PROCESSORS 2)
    add_test(NAME cli.hertz COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/hertz_test.sh $<TARGET_FILE:booming>)
    set_tests_properties(cli.hertz PROPERTIES LABELS unit)
    add_test(NAME cli.sonify_is_the_tone COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/sonify_test.sh $<TARGET_FILE:booming>)
    set_tests_properties(cli.sonify_is_the_tone PROPERTIES LABELS physics)
    add_test(NAME cli.render_video COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/render_video_test.sh $<TARGET_FILE:booming>)
    set_tests_properties(cli.render_video PROPERTIES LABELS render PROCESSORS 2)
    # cmake --install into a temporary prefix; the installed booming's main job from another folder.
    add_test(NAME cli.installed COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/install_test.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR})
    set_tests_properties(cli.installed PROPERTIES LABELS render PROCESSORS 2)
    add_test(NAME cli.stop_render_and_explore COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/signal_render_explore_test.sh
                                                      $<TARGET_FILE:booming>)
    set_tests_properties(cli.stop_render_and_explore PROPERTIES LABELS render)
    # The explorer: a window under Xvfb driven by xdotool, a browser (headless Chromium through ChromeDriver),
    # a scripted demo into a video.
    add_test(NAME cli.explore_window COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/explore_window_test.sh $<TARGET_FILE:booming>)
    add_test(NAME cli.explore_browser COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/explore_browser_test.py
                                              $<TARGET_FILE:booming>)
    add_test(NAME cli.explore_script COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/explore_script_test.sh $<TARGET_FILE:booming>)
    set_tests_properties(cli.explore_window cli.explore_browser cli.explore_script PROPERTIES LABELS render PROCESSORS 2
                         TIMEOUT 300)
  endif()
  add_test(NAME cli.reproduce_smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/reproduce_smoke_test.sh $<TARGET_FILE:booming>)
  set_tests_properties(cli.reproduce_smoke PROPERTIES LABELS physics PROCESSORS 2)
  add_test(NAME cli.sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_test.sh $<TARGET_FILE:booming>)
  set_tests_properties(cli.sweep PROPERTIES LABELS physics PROCESSORS 2)
  add_test(NAME cli.export_opens_in_lammps COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/export_lammps_test.sh
                                                   $<TARGET_FILE:booming>)
  set_tests_properties(cli.export_opens_in_lammps PROPERTIES LABELS physics PROCESSORS 2)
  # The run's files in other tools: trajectory.h5 and state.h5 in MDAnalysis, trajectory.xdmf in every XDMF
  # reader of ParaView (skipped, and reported so, where pvpython is not installed).
  add_test(NAME cli.trajectory_opens_in_mdanalysis COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/mdanalysis_test.sh
                                                           $<TARGET_FILE:booming>)
  add_test(NAME cli.trajectory_opens_in_paraview COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/paraview_test.sh
                                                         $<TARGET_FILE:booming>)
  set_tests_properties(cli.trajectory_opens_in_mdanalysis cli.trajectory_opens_in_paraview PROPERTIES LABELS unit)
  set_tests_properties(cli.trajectory_opens_in_paraview PROPERTIES SKIP_REGULAR_EXPRESSION "^skipped:")
endif()
