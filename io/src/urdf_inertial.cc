#include "orthodyn/io/urdf_inertial.h"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"

namespace orthodyn {

Body BodyFromUrdfInertial(std::string name, const UrdfInertial& in) {
  const Vec3 rpy = in.rpy;
  if (!rpy.allFinite()) {
    throw ModelError(fmt::format("Body(): body '{}': inertial rpy is not finite (got [{}])", name,
                                 fmt::streamed(rpy.transpose())));
  }
  Mat3 J_inertial;
  J_inertial << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  Mat3 J_body = J_inertial;
  // a non-finite entry is left for Body to report, unrotated, as the file wrote it
  if (J_inertial.allFinite()) {
    const Mat3 R = RotationFromRpy(rpy);
    J_body = R * J_inertial * R.transpose();
  }
  return Body(std::move(name), in.mass, in.xyz, J_body);
}

}  // namespace orthodyn
