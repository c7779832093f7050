#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "orthodyn/core/joint.h"
#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

/// A force element written as rows of the saddle-point system instead of as an explicit force
/// (DESIGN §4, "stiff force elements as compliant rows"): scalar functions g_i(x) of the element's
/// bodies, zero at rest, with one stiffness k ≥ 0 and one damping d ≥ 0 (not both zero). The
/// element's force is −(k g_i + d ġ_i) ∂g_i/∂x; an integrator that takes these rows solves for it
/// together with the joint forces, so that a stiff element costs a positive diagonal in the Schur
/// complement instead of a step-size limit.
///
/// To the solvers it is a Joint (bodies, rows g, Jacobian ∂g/∂x, γ = −ẋᵀ∇²g ẋ); it is never one of
/// the model's joints, and messages name it as the force element it comes from.
class ORTHODYN_EXPORT CompliantRows : public Joint {
 public:
  std::string_view type_name() const override { return "compliant rows"; }
  double stiffness() const { return stiffness_; }
  double damping() const { return damping_; }

 protected:
  CompliantRows(std::string element_name, std::vector<BodyIndex> bodies, double stiffness,
                double damping);

 private:
  double stiffness_, damping_;
};

}  // namespace orthodyn
