// JointRegistry::WithBuiltins(): the built-in joints register exactly as a plugin's would.

#include <memory>

#include "orthodyn/joints/coordinate_coupling.h"
#include "orthodyn/joints/cylindrical.h"
#include "orthodyn/joints/distance.h"
#include "orthodyn/joints/planar.h"
#include "orthodyn/joints/point_in_plane.h"
#include "orthodyn/joints/point_on_line.h"
#include "orthodyn/joints/prismatic.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/joints/revolute.h"
#include "orthodyn/joints/spherical.h"
#include "orthodyn/joints/universal.h"
#include "orthodyn/joints/weld.h"

namespace orthodyn {

namespace {
template <typename JointType>
JointFactory MakeFactory() {
  return [](const JointSpec& spec, const ModelBuilder&) -> std::unique_ptr<Joint> {
    return std::make_unique<JointType>(spec);
  };
}
}  // namespace

JointRegistry JointRegistry::WithBuiltins() {
  JointRegistry registry;
  registry.Register("revolute", MakeFactory<RevoluteJoint>());
  // URDF's continuous joint is a revolute joint without limits; type_name() reports the alias.
  registry.Register("continuous", MakeFactory<RevoluteJoint>());
  registry.Register("prismatic", MakeFactory<PrismaticJoint>());
  registry.Register("spherical", MakeFactory<SphericalJoint>());
  registry.Register("universal", MakeFactory<UniversalJoint>());
  registry.Register("cylindrical", MakeFactory<CylindricalJoint>());
  registry.Register("planar", MakeFactory<PlanarJoint>());
  registry.Register("weld", MakeFactory<WeldJoint>());
  registry.Register("fixed", MakeFactory<WeldJoint>());
  registry.Register("distance", MakeFactory<DistanceJoint>());
  registry.Register("point_on_line", MakeFactory<PointOnLineJoint>());
  registry.Register("point_in_plane", MakeFactory<PointInPlaneJoint>());
  registry.Register("coupling", JointFactory(&CoordinateCoupling::Create));
  return registry;
}

}  // namespace orthodyn
