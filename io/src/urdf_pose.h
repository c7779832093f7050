#pragma once

// urdfdom's poses and vectors as orthodyn's X = [R | p], and as text for messages.

#include <fmt/format.h>
#include <urdf_model/pose.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "orthodyn/core/types.h"

namespace orthodyn::internal {

inline Mat34 Compose(const Mat34& X_AB, const Mat34& X_BC) {
  Mat34 X_AC;
  X_AC.leftCols<3>() = X_AB.leftCols<3>() * X_BC.leftCols<3>();
  X_AC.col(3) = X_AB.leftCols<3>() * X_BC.col(3) + X_AB.col(3);
  return X_AC;
}

inline bool Finite(const urdf::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

inline bool Finite(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  return Finite(pose.position) && std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.z) &&
         std::isfinite(r.w);
}

inline std::string Str(const urdf::Vector3& v) { return fmt::format("{} {} {}", v.x, v.y, v.z); }

inline std::string Str(const urdf::Pose& pose) {
  return fmt::format("xyz '{}', rotation (x, y, z, w) = ({}, {}, {}, {})", Str(pose.position),
                     pose.rotation.x, pose.rotation.y, pose.rotation.z, pose.rotation.w);
}

inline Vec3 ToVec3(const urdf::Vector3& v) { return Vec3(v.x, v.y, v.z); }

// urdfdom keeps an origin's rpy as a quaternion; normalizing removes its last-bit error.
inline Mat34 ToPose(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  Mat34 X;
  X.leftCols<3>() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  X.col(3) = ToVec3(pose.position);
  return X;
}

}  // namespace orthodyn::internal
