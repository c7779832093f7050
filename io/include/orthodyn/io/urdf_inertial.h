#pragma once

#include <string>

#include "orthodyn/core/body.h"
#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

/// A body's inertia as URDF writes it: the mass, the inertial frame (origin xyz and rpy in the body
/// frame) and the six entries of the inertia tensor about the centre of mass in that inertial
/// frame.
struct UrdfInertial {
  double mass = 0.0;
  Vec3 xyz = Vec3::Zero();
  Vec3 rpy = Vec3::Zero();
  double ixx = 0.0, ixy = 0.0, ixz = 0.0, iyy = 0.0, iyz = 0.0, izz = 0.0;
};

/// The Body a URDF <inertial> describes, by URDF's convention: the inertial frame's rpy rotates the
/// inertia into body axes, its xyz is the centre of mass.
/// @code
///   UrdfInertial in;
///   in.mass = 2.0;
///   in.ixx = in.iyy = in.izz = 0.1;
///   const Body link = BodyFromUrdfInertial("link", in);
/// @endcode
/// @throws ModelError naming the body and the offending numbers (as Body's constructor).
ORTHODYN_EXPORT Body BodyFromUrdfInertial(std::string name, const UrdfInertial& inertial);

}  // namespace orthodyn
