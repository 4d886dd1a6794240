# Dear ImGui panels drawn offscreen. Debian's libimgui-dev ships the OpenGL3 backend as an example source;
# it is compiled here with the GL prototypes of libOSMesa instead of its own libGL loader.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_file(IMGUI_OPENGL3_BACKEND imgui_impl_opengl3.cpp
          PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH REQUIRED)
add_library(booming_ui
  imgui_gl.cpp
  plot.cpp
  plot_layout.cpp
  spectrum_panel.cpp
  figure.cpp
  live_view.cpp
  video_source.cpp
  video_pipeline.cpp
  ${IMGUI_OPENGL3_BACKEND}
)
set_source_files_properties(${IMGUI_OPENGL3_BACKEND} PROPERTIES
  COMPILE_DEFINITIONS IMGUI_IMPL_OPENGL_LOADER_CUSTOM
  COMPILE_OPTIONS "-include;${CMAKE_CURRENT_SOURCE_DIR}/gl_prototypes.h;-w")
target_include_directories(booming_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. PRIVATE /usr/include/imgui /usr/include/imgui/backends)
# live_view.hpp: what a video frame and the explorer's view share (the bed's colours, the running spectra);
# video_source.hpp, video_pipeline.hpp: a video's frames from a run's folder, or from a run as it goes.
target_link_libraries(booming_ui PUBLIC booming_render booming_analysis booming_scene booming_run PkgConfig::IMGUI
                      PRIVATE PkgConfig::OSMESA fmt::fmt booming_options)

# The explorer (booming explore; ui/explore/explore.hpp names its parts): its state and controls driven
# through a small backend interface by the frame loop; the SDL window (SDL2, with ImGui's SDL backend compiled
# from the source Debian ships among its examples), the browser (cpp-httplib) and the script player as
# backends; the engine steered by run::LiveRun.
pkg_check_modules(SDL2 REQUIRED IMPORTED_TARGET sdl2)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json REQUIRED)
find_file(IMGUI_SDL_BACKEND imgui_impl_sdl.cpp PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH REQUIRED)
set_source_files_properties(${IMGUI_SDL_BACKEND} PROPERTIES COMPILE_OPTIONS "-w")
add_library(booming_explore
  explore/explorer.cpp
  explore/controls.cpp
  explore/frame_loop.cpp
  explore/remote_input.cpp
  explore/requests.cpp
  explore/frame_server.cpp
  explore/browser.cpp
  explore/sdl_window.cpp
  explore/script.cpp
  explore/explore.cpp
  ${IMGUI_SDL_BACKEND}
)
target_include_directories(booming_explore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. PRIVATE /usr/include/imgui /usr/include/imgui/backends)
# The browser's page is found as the shipped scenes are (scene::assetDirectory(): beside the binary, under its
# prefix, or the source tree's assets/ from the build tree).
target_link_libraries(booming_explore PUBLIC booming_ui booming_run PkgConfig::SDL2 tomlplusplus::tomlplusplus
                      PRIVATE booming_sound PkgConfig::HTTPLIB nlohmann_json::nlohmann_json fmt::fmt booming_options)
booming_unity(booming_ui booming_explore)
