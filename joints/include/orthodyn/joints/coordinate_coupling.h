#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>

#include "orthodyn/core/joint.h"
#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

class ModelBuilder;

/// A linear coupling of two joints' coordinates, one constraint row:
///
///   Φ = q_f(x) − ratio · q_l(x) − offset = 0,
///
/// with q_f, q_l one position of the follower and of the leader as those joints read them from
/// their bodies. Gears, belts and URDF's <mimic> are this joint. Registered as "coupling"; its
/// attributes are `follower` and `leader` (joint names, both already in the model),
/// `ratio` (default 1), `offset` (default 0) and, for joints with several positions,
/// `follower_coordinate` / `leader_coordinate` (default 0). Its spec's bodies are left empty: they
/// are the union of the two joints' bodies, follower's first.
///
/// Angles are continuous over turns (JointInput::reference_positions), so a non-integer ratio holds
/// through any number of the leader's revolutions. G and γ come from the two joints' velocity maps,
/// so each coordinate must be one whose velocity is its time derivative (v_k = q̇_k: every built-in
/// joint but the spherical). The row is not quadratic and has no Hessian.
///
/// The coupling evaluates the model's own follower and leader joints; the Model that holds them
/// must be the one the coupling is added to.
///
/// @code
///   JointSpec gear;
///   gear.name = "gear";
///   gear.type = "coupling";
///   gear.attributes = {{"leader", "motor"}, {"follower", "wheel"}, {"ratio", "1.5"}};
///   builder.AddJoint(registry.Create(gear, builder));
/// @endcode
class ORTHODYN_EXPORT CoordinateCoupling final : public Joint {
 public:
  /// The most bodies each coupled joint may have.
  static constexpr int kMaxCoupledBodies = 4;

  /// The factory of the registry: looks the two joints up in the model being built.
  /// @throws ModelError starting with the spec's label for a missing or unknown joint, a number
  ///   that does not parse, a spec with bodies, or what the constructor refuses.
  static std::unique_ptr<Joint> Create(const JointSpec& spec, const ModelBuilder& model);

  /// @param follower, leader joints of the model this coupling will be added to.
  /// @throws ModelError naming the coupling if a coordinate is out of range or has v ≠ q̇, the two
  ///   are the same joint, or ratio or offset is not finite.
  CoordinateCoupling(JointSpec spec, const Joint& follower, int follower_coordinate,
                     const Joint& leader, int leader_coordinate, double ratio, double offset);

  std::string_view type_name() const override { return "coupling"; }
  int num_rows() const override { return 1; }
  double ratio() const { return ratio_; }
  double offset() const { return offset_; }
  const Joint& follower() const { return *follower_.joint; }
  const Joint& leader() const { return *leader_.joint; }

 private:
  void DoCalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const override;
  void DoCalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const override;
  void DoCalcGamma(const JointInput& in, Eigen::Ref<Eigen::VectorXd> gamma) const override;

  struct Side {
    const Joint* joint = nullptr;
    int coordinate = 0;
    int slot[kMaxCoupledBodies] = {};  // for the joint's k-th body, its index among this joint's
  };
  Side follower_, leader_;
  double ratio_, offset_;
};

}  // namespace orthodyn
