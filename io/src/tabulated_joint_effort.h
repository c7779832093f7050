#pragma once

// A joint effort tabulated over time, for a scene's <effort> with <sample> children: τ(t) by
// linear interpolation between the samples, held at the first (last) sample's value before
// (after) them. Applied as JointEffort applies a constant one: f += Vᵀ τ(t), V the joint's velocity
// map, so that its power is τ(t)ᵀ v.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "orthodyn/core/force_element.h"
#include "orthodyn/core/types.h"

namespace orthodyn::internal {

class TabulatedJointEffort final : public ForceElement {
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

}  // namespace orthodyn::internal
