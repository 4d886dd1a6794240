# Offscreen rendering (OSMesa: OpenGL 4.5 core on llvmpipe; libOSMesa exports the GL functions, so no libGL)
# and video encoding (libav). Depends on the engine only through plain arrays.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET GLOBAL osmesa)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
add_library(booming_render
  gl_context.cpp
  camera.cpp
  colormap.cpp
  occlusion.cpp
  sphere_renderer.cpp
  video_encoder.cpp
  png.cpp
  jpeg.cpp
)
target_include_directories(booming_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(booming_render PUBLIC Eigen3::Eigen PRIVATE PkgConfig::OSMESA PkgConfig::LIBAV booming_av booming_options)
booming_unity(booming_render)
