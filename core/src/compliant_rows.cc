#include "orthodyn/core/compliant_rows.h"

#include <utility>

namespace orthodyn {
namespace {

JointSpec CompliantSpec(std::string element_name, std::vector<BodyIndex> bodies) {
  JointSpec spec;
  spec.name = std::move(element_name);
  spec.type = "compliant rows";
  spec.bodies = std::move(bodies);
  return spec;
}

}  // namespace

CompliantRows::CompliantRows(std::string element_name, std::vector<BodyIndex> bodies,
                             double stiffness, double damping)
    : Joint(CompliantSpec(std::move(element_name), std::move(bodies))),
      stiffness_(stiffness),
      damping_(damping) {}

}  // namespace orthodyn
