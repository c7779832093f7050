#include "orthodyn/solvers/kkt_structure.h"

#include <algorithm>
#include <set>

#include "orthodyn/core/model.h"

namespace orthodyn {

namespace {

void MakeAugmentedPattern(const Model& model, KktStructure* s) {
  KktStructure::AugmentedPattern& p = s->augmented;
  const int nb = model.num_bodies();
  const int body_rows = kTangentDim * nb;
  p.size = body_rows + s->num_rows;
  std::vector<std::vector<int>> rows(static_cast<size_t>(p.size));
  auto add_body_block = [&](int row_body, int col_body) {
    if (p.FindBodyBlock(row_body, col_body) >= 0) return;
    p.body_blocks.push_back({row_body, col_body, {}});
    for (int c = 0; c < kTangentDim; ++c) {
      for (int r = (row_body == col_body) ? c : 0; r < kTangentDim; ++r) {
        rows[static_cast<size_t>(kTangentDim * col_body + c)].push_back(kTangentDim * row_body + r);
      }
    }
  };
  for (int b = 0; b < nb; ++b) add_body_block(b, b);
  for (int j = 0; j < s->num_groups; ++j) {
    const Joint& joint = model.row_group(j);
    const int off = body_rows + model.row_group_offset(j);
    for (int k1 = 0; k1 < joint.num_bodies(); ++k1) {
      const BodyIndex b1 = joint.bodies()[static_cast<size_t>(k1)];
      if (b1 == kWorld) continue;
      for (int k2 = 0; k2 < joint.num_bodies(); ++k2) {
        const BodyIndex b2 = joint.bodies()[static_cast<size_t>(k2)];
        if (b2 == kWorld || b1.value() <= b2.value()) continue;
        add_body_block(b1.value(), b2.value());
      }
      for (int c = 0; c < kTangentDim; ++c) {
        for (int r = 0; r < joint.num_rows(); ++r) {
          rows[static_cast<size_t>(kTangentDim * b1.value() + c)].push_back(off + r);
        }
      }
    }
  }
  for (int r = body_rows; r < p.size; ++r) rows[static_cast<size_t>(r)].push_back(r);

  p.col_ptr.assign(1, 0);
  for (auto& column : rows) {
    std::sort(column.begin(), column.end());
    column.erase(std::unique(column.begin(), column.end()), column.end());
    p.row_index.insert(p.row_index.end(), column.begin(), column.end());
    p.col_ptr.push_back(static_cast<int>(p.row_index.size()));
  }
  auto slot = [&](int r, int c) {
    const auto begin = p.row_index.begin() + p.col_ptr[static_cast<size_t>(c)];
    const auto end = p.row_index.begin() + p.col_ptr[static_cast<size_t>(c) + 1];
    const auto it = std::lower_bound(begin, end, r);
    return static_cast<int>(it - p.row_index.begin());
  };
  for (auto& block : p.body_blocks) {
    for (int c = 0; c < kTangentDim; ++c) {
      const int col = kTangentDim * block.col_body + c;
      const int first_row = (block.row_body == block.col_body) ? c : 0;
      block.col_start.push_back(slot(kTangentDim * block.row_body + first_row, col) - first_row);
    }
  }
  p.a_col_start.resize(static_cast<size_t>(s->num_groups));
  for (int j = 0; j < s->num_groups; ++j) {
    const Joint& joint = model.row_group(j);
    const int off = body_rows + model.row_group_offset(j);
    auto& starts = p.a_col_start[static_cast<size_t>(j)];
    starts.resize(static_cast<size_t>(joint.num_bodies()));
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      if (b == kWorld) continue;
      for (int c = 0; c < kTangentDim; ++c) {
        starts[static_cast<size_t>(k)].push_back(slot(off, kTangentDim * b.value() + c));
      }
    }
  }
  for (int r = body_rows; r < p.size; ++r) p.diagonal_slot.push_back(slot(r, r));
}

}  // namespace

std::shared_ptr<const KktStructure> MakeKktStructure(const Model& model, ReducedSolve method,
                                                     bool with_compliant_rows) {
  auto s = std::make_shared<KktStructure>();
  s->use_augmented = method == ReducedSolve::kAugmented;
  for (int b = 0; b < model.num_bodies(); ++b) {
    if (!model.body(BodyIndex(b)).has_definite_tangent_inertia()) s->use_augmented = true;
  }
  // The augmented path refines against δ = 0 on every row; compliant rows, whose (2,2) entries
  // are not 0, are not part of it, and their elements stay explicit there.
  s->compliant_rows = with_compliant_rows && !s->use_augmented && model.num_compliant_groups() > 0;
  s->num_groups = model.num_joints() + (s->compliant_rows ? model.num_compliant_groups() : 0);
  s->num_joint_rows = model.num_joint_rows();
  s->num_rows = s->num_joint_rows + (s->compliant_rows ? model.num_compliant_rows() : 0);
  const int nj = s->num_groups;
  s->body_joints.resize(static_cast<size_t>(model.num_bodies()));
  for (int j = 0; j < nj; ++j) {
    const Joint& joint = model.row_group(j);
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
    const int m_c = model.row_group(jc).num_rows();
    for (int ci = 0; ci < m_c; ++ci) {
      int count = 0;
      for (int jr : lower_neighbours[static_cast<size_t>(jc)]) {
        const int m_r = model.row_group(jr).num_rows();
        const int off_r = model.row_group_offset(jr);
        const int first = (jr == jc) ? ci : 0;
        if (ci == 0) block_offset[static_cast<size_t>(jc)].emplace_back(jr, count);
        for (int ri = first; ri < m_r; ++ri) s->row_index.push_back(off_r + ri);
        count += m_r - first;
      }
      s->col_ptr.push_back(static_cast<int>(s->row_index.size()));
    }
  }

  auto column_start = [&](int jr, int jc, int ci) {
    const int off_c = model.row_group_offset(jc);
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
        const int m_c = model.row_group(j2).num_rows();
        s->couplings.push_back(
            {j1, j2, k1, k2, static_cast<int>(b), static_cast<int>(s->col_starts.size()), m_c});
        for (int ci = 0; ci < m_c; ++ci) s->col_starts.push_back(column_start(j1, j2, ci));
      }
    }
  }
  // The structure lives as long as the Model's Workspaces: keep no growth slack.
  for (std::vector<int>* v : {&s->col_ptr, &s->row_index, &s->row_joint, &s->col_starts}) {
    v->shrink_to_fit();
  }
  s->couplings.shrink_to_fit();
  if (s->use_augmented) MakeAugmentedPattern(model, s.get());
  return s;
}

int KktStructure::AugmentedPattern::FindBodyBlock(int row_body, int col_body) const {
  for (size_t i = 0; i < body_blocks.size(); ++i) {
    if (body_blocks[i].row_body == row_body && body_blocks[i].col_body == col_body) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace orthodyn
