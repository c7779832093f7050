// Redundant joint rows in TangentKktSolver (redundant_rows.h): whether a model can have them,
// and which rows they are at the first factorization of a run.
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <Eigen/SparseQR>
#include <cmath>
#include <numeric>
#include <vector>

#include "orthodyn/core/model.h"
#include "orthodyn/solvers/redundant_rows.h"
#include "orthodyn/solvers/tangent_kkt_solver.h"

namespace orthodyn {

// Rows of different joints can depend on each other only through a cycle of joints, or through
// a joint that does not join exactly two bodies (a coupling of joint coordinates). A forest of
// two-body joints, each with independent rows, has a Jacobian of full row rank.
bool TangentKktSolver::MayHaveRedundantRows() const {
  const Model& model = *model_;
  std::vector<int> parent(static_cast<size_t>(model.num_bodies() + 1));
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int v) {
    while (parent[static_cast<size_t>(v)] != v) {
      v = parent[static_cast<size_t>(v)] =
          parent[static_cast<size_t>(parent[static_cast<size_t>(v)])];
    }
    return v;
  };
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    if (joint.num_bodies() != 2) return true;
    const auto node = [](BodyIndex b) { return b == kWorld ? 0 : b.value() + 1; };
    const int a = root(node(joint.bodies()[0])), b = root(node(joint.bodies()[1]));
    if (a == b) return true;
    parent[static_cast<size_t>(a)] = b;
  }
  return false;
}

RedundantRows TangentKktSolver::DetectRedundantRows(double tolerance) const {
  const Model& model = *model_;
  RedundantRows found;
  found.num_joint_rows = model.num_joint_rows();
  if (found.num_joint_rows == 0) return found;
  if (!may_have_redundant_rows_) return found;
  // Âᵀ: one column per joint row, scaled to unit length, in row order (natural ordering, so that
  // the later rows are the ones found dependent).
  std::vector<Eigen::Triplet<double>> entries;
  for (int j = 0; j < model.num_joints(); ++j) {
    const GroupLayout& group = groups_[static_cast<size_t>(j)];
    // G T from G: on the Schur path A_ holds it whitened, which would change the rows' scaling
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(group.rows, kTangentDim * group.num_slots);
    for (int k = 0; k < group.num_slots; ++k) {
      if (slot_body_[static_cast<size_t>(group.first_slot + k)] >= 0) {
        TangentJacobianOfSlot(j, k,
                              A.data() + static_cast<std::ptrdiff_t>(group.rows) * kTangentDim * k);
      }
    }
    for (int r = 0; r < group.rows; ++r) {
      double norm2 = 0.0;
      for (int k = 0; k < group.num_slots; ++k) {
        if (slot_body_[static_cast<size_t>(group.first_slot + k)] < 0) continue;
        norm2 += A.row(r).segment<kTangentDim>(kTangentDim * k).squaredNorm();
      }
      if (!(norm2 > 0.0)) continue;  // a vanishing row: the factorization names it
      const double scale = 1.0 / std::sqrt(norm2);
      for (int k = 0; k < group.num_slots; ++k) {
        const int b = slot_body_[static_cast<size_t>(group.first_slot + k)];
        if (b < 0) continue;
        for (int c = 0; c < kTangentDim; ++c) {
          const double value = A(r, kTangentDim * k + c);
          if (value != 0.0)
            entries.emplace_back(kTangentDim * b + c, group.offset + r, scale * value);
        }
      }
    }
  }
  Eigen::SparseMatrix<double> At(kTangentDim * model.num_bodies(), found.num_joint_rows);
  At.setFromTriplets(entries.begin(), entries.end());
  At.makeCompressed();
  Eigen::SparseQR<Eigen::SparseMatrix<double>, Eigen::NaturalOrdering<int>> qr;
  qr.setPivotThreshold(tolerance);
  qr.compute(At);
  if (qr.info() != Eigen::Success) return found;  // the factorization reports what is wrong
  const auto& permutation = qr.colsPermutation().indices();
  std::vector<int> dependent;
  for (Eigen::Index k = qr.rank(); k < permutation.size(); ++k) dependent.push_back(permutation(k));
  std::sort(dependent.begin(), dependent.end());
  for (const int row : dependent) {
    const int j = structure_->row_joint[static_cast<size_t>(row)];
    found.rows.push_back({row, JointIndex(j), row - model.joint_row_offset(JointIndex(j))});
  }
  return found;
}

}  // namespace orthodyn
