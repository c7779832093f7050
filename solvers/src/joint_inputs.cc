#include "orthodyn/solvers/joint_inputs.h"

#include "orthodyn/core/model.h"
#include "orthodyn/core/world.h"

namespace orthodyn {
JointInputs::JointInputs(const Model& model, int num_groups) : model_(&model) {
  if (num_groups < 0) num_groups = model.num_joints();
  size_t total = 0;
  for (int j = 0; j < num_groups; ++j) {
    offsets_.push_back(total);
    total += static_cast<size_t>(model.row_group(j).num_bodies());
    for (const BodyIndex b : model.row_group(j).bodies()) {
      slot_body_.push_back(b == kWorld ? -1 : b.value());
    }
  }
  x_ptrs_.assign(total, kWorldCoordinates);
  xdot_ptrs_.assign(total, kWorldVelocity);
  inputs_.resize(static_cast<size_t>(num_groups));
}

void JointInputs::Bind(const Eigen::VectorXd& x, const Eigen::VectorXd* xdot, double t,
                       const Eigen::VectorXd* reference_positions) {
  const double* reference =
      reference_positions != nullptr && reference_positions->size() == model_->num_joint_positions()
          ? reference_positions->data()
          : nullptr;
  // The joints' bodies were read once, at construction (bodies() is behind a virtual call).
  for (size_t i = 0; i < slot_body_.size(); ++i) {
    const int b = slot_body_[i];
    if (b < 0) {
      x_ptrs_[i] = kWorldCoordinates;
      xdot_ptrs_[i] = kWorldVelocity;
    } else {
      x_ptrs_[i] = x.data() + kBodyCoords * b;
      xdot_ptrs_[i] = xdot != nullptr ? xdot->data() + kBodyCoords * b : nullptr;
    }
  }
  for (int j = 0; j < num_groups(); ++j) {
    const size_t off = offsets_[static_cast<size_t>(j)];
    JointInput& in = inputs_[static_cast<size_t>(j)];
    in.t = t;
    in.x = x_ptrs_.data() + off;
    in.xdot = xdot != nullptr ? xdot_ptrs_.data() + off : nullptr;
    in.reference_positions = reference;
  }
}

void CalcJointResiduals(const Model& model, const JointInputs& inputs,
                        Eigen::Ref<Eigen::VectorXd> phi) {
  CalcRowGroupResiduals(model, inputs, 0, inputs.num_groups(), phi);
}

void CalcRowGroupResiduals(const Model& model, const JointInputs& inputs, int first_group,
                           int end_group, Eigen::Ref<Eigen::VectorXd> phi) {
  for (int j = first_group; j < end_group; ++j) {
    const Joint& joint = model.row_group(j);
    joint.CalcResidual(inputs.input(j), phi.segment(model.row_group_offset(j), joint.num_rows()));
  }
}

void CalcOrthonormalityResiduals(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> phi) {
  const Eigen::Index nb = x.size() / kBodyCoords;
  for (Eigen::Index b = 0; b < nb; ++b) {
    const Eigen::Map<const Mat34> X(x.data() + kBodyCoords * b);
    const Mat3 C = X.leftCols<3>().transpose() * X.leftCols<3>() - Mat3::Identity();
    phi.segment<kOrthonormalityRows>(kOrthonormalityRows * b) << C(0, 0), C(0, 1), C(0, 2), C(1, 1),
        C(1, 2), C(2, 2);
  }
}

}  // namespace orthodyn
