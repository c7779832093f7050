#include "constraint_hessian.h"

#include <algorithm>

#include "orthodyn/core/model.h"
#include "orthodyn/solvers/joint_inputs.h"

namespace orthodyn::internal {

ConstraintHessian::ConstraintHessian(const Model& model, int num_groups)
    : model_(&model), num_groups_(num_groups) {
  Eigen::Index largest = 0;
  for (int g = 0; g < num_groups; ++g) {
    const Joint& group = model.row_group(g);
    const Eigen::Index n = kBodyCoords * group.num_bodies();
    H_.Add(n, n);
    first_slot_.push_back(static_cast<int>(slot_body_.size()));
    for (BodyIndex b : group.bodies()) slot_body_.push_back(b == kWorld ? -1 : b.value());
    largest = std::max(largest, n);
  }
  first_slot_.push_back(static_cast<int>(slot_body_.size()));
  Lambda_.assign(static_cast<size_t>(model.num_bodies()), Mat3::Zero());
  gathered_.setZero(largest);
  product_.setZero(largest);
}

void ConstraintHessian::Assemble(const JointInputs& inputs, const Eigen::VectorXd& mu,
                                 const std::vector<Mat3>& Lambda) {
  for (int g = 0; g < num_groups_; ++g) {
    const Joint& group = model_->row_group(g);
    Eigen::Map<Eigen::MatrixXd> H = H_[static_cast<size_t>(g)];
    H.setZero();
    group.AddHessianContraction(inputs.input(g),
                                mu.segment(model_->row_group_offset(g), group.num_rows()), H);
  }
  std::copy(Lambda.begin(), Lambda.end(), Lambda_.begin());
}

void ConstraintHessian::Multiply(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::VectorXd* out) {
  const int nb = model_->num_bodies();
  for (int b = 0; b < nb; ++b) {
    Eigen::Map<Mat34> out_b(out->data() + kBodyCoords * b);
    const Eigen::Map<const Mat34> v_b(v.data() + kBodyCoords * b);
    out_b.leftCols<3>().noalias() = v_b.leftCols<3>() * Lambda_[static_cast<size_t>(b)];
    out_b.col(3).setZero();
  }
  for (int g = 0; g < num_groups_; ++g) {
    const auto H = H_[static_cast<size_t>(g)];
    const int first = first_slot_[static_cast<size_t>(g)];
    const int slots = first_slot_[static_cast<size_t>(g) + 1] - first;
    const Eigen::Index n = kBodyCoords * slots;
    for (int k = 0; k < slots; ++k) {
      const int b = slot_body_[static_cast<size_t>(first + k)];
      // The world's coordinates are constant: its columns meet no motion, its rows no unknown.
      if (b < 0) {
        gathered_.segment<kBodyCoords>(kBodyCoords * k).setZero();
      } else {
        gathered_.segment<kBodyCoords>(kBodyCoords * k) = v.segment<kBodyCoords>(kBodyCoords * b);
      }
    }
    product_.head(n).noalias() = H * gathered_.head(n);
    for (int k = 0; k < slots; ++k) {
      const int b = slot_body_[static_cast<size_t>(first + k)];
      if (b >= 0) {
        out->segment<kBodyCoords>(kBodyCoords * b) +=
            product_.segment<kBodyCoords>(kBodyCoords * k);
      }
    }
  }
}

}  // namespace orthodyn::internal
