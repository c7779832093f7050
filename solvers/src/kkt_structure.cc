#include "orthodyn/solvers/kkt_structure.h"

#include <algorithm>
#include <set>

#include "orthodyn/core/model.h"

namespace orthodyn {

std::shared_ptr<const KktStructure> MakeKktStructure(const Model& model) {
  auto s = std::make_shared<KktStructure>();
  const int nj = model.num_joints();
  s->num_rows = model.num_joint_rows();
  s->body_joints.resize(static_cast<size_t>(model.num_bodies()));
  for (int j = 0; j < nj; ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      if (b != kWorld) s->body_joints[static_cast<size_t>(b.value())].emplace_back(j, k);
    }
    for (int r = 0; r < joint.num_rows(); ++r) s->row_joint.push_back(j);
  }

  // Joints adjacent to joint j with a larger or equal index: they fill column blocks of j.
  std::vector<std::set<int>> lower_neighbours(static_cast<size_t>(nj));
  for (int j = 0; j < nj; ++j) lower_neighbours[static_cast<size_t>(j)].insert(j);
  for (const auto& touching : s->body_joints) {
    for (const auto& [j1, k1] : touching) {
      for (const auto& [j2, k2] : touching) {
        if (j1 >= j2) lower_neighbours[static_cast<size_t>(j2)].insert(j1);
      }
    }
  }

  // Columns of joint jc hold, in row order, the rows of every lower neighbour jr (for jr = jc only
  // the rows at or below the diagonal). block_offset[jc] records each block's offset in column 0.
  s->col_ptr.assign(1, 0);
  std::vector<std::vector<std::pair<int, int>>> block_offset(static_cast<size_t>(nj));
  for (int jc = 0; jc < nj; ++jc) {
    const int m_c = model.joint(JointIndex(jc)).num_rows();
    for (int ci = 0; ci < m_c; ++ci) {
      int count = 0;
      for (int jr : lower_neighbours[static_cast<size_t>(jc)]) {
        const int m_r = model.joint(JointIndex(jr)).num_rows();
        const int off_r = model.joint_row_offset(JointIndex(jr));
        const int first = (jr == jc) ? ci : 0;
        if (ci == 0) block_offset[static_cast<size_t>(jc)].emplace_back(jr, count);
        for (int ri = first; ri < m_r; ++ri) s->row_index.push_back(off_r + ri);
        count += m_r - first;
      }
      s->col_ptr.push_back(static_cast<int>(s->row_index.size()));
    }
  }

  auto column_start = [&](int jr, int jc, int ci) {
    const int off_c = model.joint_row_offset(JointIndex(jc));
    int in_column = 0;
    for (const auto& [joint, offset] : block_offset[static_cast<size_t>(jc)]) {
      if (joint == jr) {
        // block offsets were recorded for column 0; in column ci the diagonal block has ci fewer
        // rows above the later blocks, and itself starts at row ci
        in_column = (jr == jc) ? 0 : offset - ci;
        break;
      }
    }
    const int base = s->col_ptr[static_cast<size_t>(off_c + ci)] + in_column;
    return (jr == jc) ? base - ci : base;
  };

  for (size_t b = 0; b < s->body_joints.size(); ++b) {
    for (const auto& [j1, k1] : s->body_joints[b]) {
      for (const auto& [j2, k2] : s->body_joints[b]) {
        if (j1 < j2) continue;
        KktStructure::Coupling c{j1, j2, k1, k2, static_cast<int>(b), {}};
        const int m_c = model.joint(JointIndex(j2)).num_rows();
        for (int ci = 0; ci < m_c; ++ci) c.col_start.push_back(column_start(j1, j2, ci));
        s->couplings.push_back(std::move(c));
      }
    }
  }
  return s;
}

}  // namespace orthodyn
