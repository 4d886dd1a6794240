#pragma once
// Cameras for the chute (x downslope, y across, z base-normal), as Eigen matrices. Units: d.

#include <Eigen/Core>
#include <string>

namespace booming::render {

enum class CameraPreset {
  Side,     // across the flow (along +y): the whole depth, x to the right, z up
  Oblique,  // from above and to the side, the 3D view
  Top,      // down onto the surface
};

// Parses "side" | "oblique" | "top"; throws RenderError naming the choices.
CameraPreset parseCameraPreset(const std::string& name);

struct Camera {
  Eigen::Vector3f eye{0.0f, -30.0f, 10.0f};
  Eigen::Vector3f target{0.0f, 0.0f, 0.0f};
  Eigen::Vector3f up{0.0f, 0.0f, 1.0f};
  float fovY = 0.6f;  // radians
  float nearPlane = 0.5f;
  float farPlane = 500.0f;

  Eigen::Matrix4f view() const;
  Eigen::Matrix4f projection(float aspect) const;
};

// Frames the periodic cell [0, lx] x [0, ly] x [0, height] for the preset, at the image's aspect ratio,
// then orbits (degrees about the vertical through the cell's centre) and zooms (> 1 comes closer).
Camera frameCell(CameraPreset preset, float lx, float ly, float height, float aspect, float orbitDegrees = 0.0f,
                 float zoom = 1.0f);

}  // namespace booming::render
