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
  ${IMGUI_OPENGL3_BACKEND}
)
set_source_files_properties(${IMGUI_OPENGL3_BACKEND} PROPERTIES
  COMPILE_DEFINITIONS IMGUI_IMPL_OPENGL_LOADER_CUSTOM
  COMPILE_OPTIONS "-include;${CMAKE_CURRENT_SOURCE_DIR}/gl_prototypes.h;-w")
target_include_directories(booming_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. PRIVATE /usr/include/imgui /usr/include/imgui/backends)
# live_view.hpp: what a video frame and the explorer's view share (the bed's colours, the running spectra).
target_link_libraries(booming_ui PUBLIC booming_render booming_analysis booming_scene PkgConfig::IMGUI
                      PRIVATE PkgConfig::OSMESA fmt::fmt booming_options)
