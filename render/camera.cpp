#include "camera.hpp"

#include <numbers>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "gl_context.hpp"

namespace booming::render {

CameraPreset parseCameraPreset(const std::string& name) {
  if (name == "side") return CameraPreset::Side;
  if (name == "oblique") return CameraPreset::Oblique;
  if (name == "top") return CameraPreset::Top;
  throw RenderError("unknown camera '" + name + "': choose side, oblique or top");
}

Eigen::Matrix4f Camera::view() const {
  const Eigen::Vector3f f = (target - eye).normalized();
  const Eigen::Vector3f s = f.cross(up).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4f Camera::projection(float aspect) const {
  const float t = 1.0f / std::tan(0.5f * fovY);
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = (farPlane + nearPlane) / (nearPlane - farPlane);
  p(2, 3) = 2.0f * farPlane * nearPlane / (nearPlane - farPlane);
  p(3, 2) = -1.0f;
  return p;
}

Camera frameCell(CameraPreset preset, float lx, float ly, float height, float aspect, float orbitDegrees, float zoom) {
  Camera c;
  const Eigen::Vector3f centre(0.5f * lx, 0.5f * ly, 0.5f * height);
  c.target = centre;
  // Distance at which a box of half-extents (w, h) fills the view, with a margin.
  const auto distanceFor = [&](float halfWidth, float halfHeight) {
    const float vertical = halfHeight / std::tan(0.5f * c.fovY);
    const float horizontal = halfWidth / (std::tan(0.5f * c.fovY) * aspect);
    return 1.1f * std::max(vertical, horizontal);
  };
  Eigen::Vector3f direction(0.0f, -1.0f, 0.0f);  // from the target to the eye
  float distance = 0.0f;
  switch (preset) {
    case CameraPreset::Side:
      direction = Eigen::Vector3f(0.0f, -1.0f, 0.0f);
      distance = distanceFor(0.5f * lx, 0.5f * height) + 0.5f * ly;
      break;
    case CameraPreset::Oblique:
      direction = Eigen::Vector3f(0.45f, -0.8f, 0.55f).normalized();
      distance = 1.25f * distanceFor(0.5f * std::hypot(lx, ly), 0.5f * std::hypot(height, ly));
      break;
    case CameraPreset::Top:
      direction = Eigen::Vector3f(0.0f, -0.02f, 1.0f).normalized();
      distance = distanceFor(0.5f * lx, 0.5f * ly) + height;
      break;
  }
  const float a = orbitDegrees * std::numbers::pi_v<float> / 180.0f;
  const Eigen::Vector3f orbited(std::cos(a) * direction.x() - std::sin(a) * direction.y(),
                                std::sin(a) * direction.x() + std::cos(a) * direction.y(), direction.z());
  c.eye = centre + orbited * (distance / std::max(zoom, 1e-3f));
  c.nearPlane = std::max(0.1f, 0.05f * distance);
  c.farPlane = 4.0f * distance + 4.0f * (lx + ly + height);
  return c;
}

}  // namespace booming::render
