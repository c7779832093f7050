#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "orthodyn/core/compliant_rows.h"
#include "orthodyn/core/force_element.h"
#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

/// A constant effort τ on a joint's velocities (torque for a revolute, force for a prismatic):
/// f += Vᵀ τ, with V the joint's velocity map, so that its power is τᵀ v.
class ORTHODYN_EXPORT JointEffort final : public ForceElement {
 public:
  JointEffort(std::string name, JointIndex joint, Eigen::VectorXd tau);
  void AddGeneralizedForce(const Model& model, const State& state,
                           Eigen::Ref<Eigen::VectorXd> f) const override;
  void CheckModel(const Model& model) const override;

 private:
  JointIndex joint_;
  Eigen::VectorXd tau_;
};

/// An effort on a joint's velocities tabulated over time: τ(t) by linear interpolation between the
/// samples, held at the first (last) sample's value before (after) them; applied as JointEffort,
/// f += Vᵀ τ(t).
class ORTHODYN_EXPORT TabulatedJointEffort final : public ForceElement {
 public:
  /// `times` strictly increasing, one column of `values` (nv × samples) per time.
  /// @throws ModelError naming the element for unsorted times, sizes that do not match or a value
  ///   that is not finite.
  TabulatedJointEffort(std::string name, JointIndex joint, std::vector<double> times,
                       Eigen::MatrixXd values);
  void AddGeneralizedForce(const Model& model, const State& state,
                           Eigen::Ref<Eigen::VectorXd> f) const override;
  void CheckModel(const Model& model) const override;

 private:
  JointIndex joint_;
  std::vector<double> times_;
  Eigen::MatrixXd values_;
};

/// A spring-damper on a joint's coordinates: τ = −k (q − q₀) − d v, coordinate by coordinate
/// (q₀ has one entry per position; used for joints whose positions and velocities correspond one
/// to one: nq = nv). URDF's <dynamics damping> is this element with k = 0.
///
/// By default it takes the compliant path (rows g = q − q₀ with Jacobian V, the joint's velocity
/// map), so that a stiff spring or a damper on a light link does not limit the step; on a joint
/// whose velocities are not the rates of its positions (spherical) it is explicit whatever the
/// path asked for.
class ORTHODYN_EXPORT JointSpringDamper final : public ForceElement {
 public:
  JointSpringDamper(std::string name, JointIndex joint, double stiffness, double damping,
                    Eigen::VectorXd rest_position, ForcePath path = ForcePath::kCompliant);
  void AddGeneralizedForce(const Model& model, const State& state,
                           Eigen::Ref<Eigen::VectorXd> f) const override;
  void CheckModel(const Model& model) const override;
  bool is_conservative() const override { return damping_ == 0.0; }
  bool depends_on_velocity() const override { return damping_ != 0.0; }
  /// ½ k |q − q₀|².
  double PotentialEnergy(const Model& model, const State& state) const override;
  std::unique_ptr<CompliantRows> MakeCompliantRows(const Model& model) const override;
  JointIndex joint() const { return joint_; }
  double stiffness() const { return stiffness_; }
  double damping() const { return damping_; }
  const Eigen::VectorXd& rest_position() const { return rest_; }
  ForcePath path() const { return path_; }

 private:
  JointIndex joint_;
  double stiffness_, damping_;
  Eigen::VectorXd rest_;
  ForcePath path_;
};

/// A linear spring-damper between two body points (either body may be the world): the force
/// along the line is k (L − L₀) + d L̇, pulling the points together when stretched. By default
/// it takes the compliant path (one row g = L − L₀); the direction of the line is undefined at
/// L = 0, where that row's Jacobian vanishes (use the explicit path for springs of rest length 0).
class ORTHODYN_EXPORT PointSpringDamper final : public ForceElement {
 public:
  PointSpringDamper(std::string name, BodyIndex body_a, const Vec3& point_a, BodyIndex body_b,
                    const Vec3& point_b, double stiffness, double damping, double rest_length,
                    ForcePath path = ForcePath::kCompliant);
  void AddGeneralizedForce(const Model& model, const State& state,
                           Eigen::Ref<Eigen::VectorXd> f) const override;
  void CheckModel(const Model& model) const override;
  bool is_conservative() const override { return damping_ == 0.0; }
  bool depends_on_velocity() const override { return damping_ != 0.0; }
  /// ½ k (L − L₀)².
  double PotentialEnergy(const Model& model, const State& state) const override;
  std::unique_ptr<CompliantRows> MakeCompliantRows(const Model& model) const override;

 private:
  BodyIndex body_a_, body_b_;
  Vec3 point_a_, point_b_;
  double stiffness_, damping_, rest_length_;
  ForcePath path_;
};

}  // namespace orthodyn
