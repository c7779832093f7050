#include "orthodyn/solvers/block_tree_cholesky.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <queue>
#include <set>
#include <unordered_map>
#include <utility>

#include "cholesky_factor_inverse.h"
#include "orthodyn/core/error.h"
#include "small_blocks.h"

namespace orthodyn {
namespace {

std::int64_t PairKey(int a, int b) {
  return (static_cast<std::int64_t>(std::min(a, b)) << 32) |
         static_cast<std::uint32_t>(std::max(a, b));
}

// Maximum cardinality search: visit next the group with most visited neighbours. For a chordal
// graph the reverse of the visit order eliminates without fill (Tarjan and Yannakakis, 1984).
std::vector<int> MaximumCardinalityOrder(const std::vector<std::vector<int>>& adjacent) {
  const auto count = static_cast<int>(adjacent.size());
  std::vector<int> weight(adjacent.size(), 0);
  std::vector<char> visited(adjacent.size(), 0);
  std::priority_queue<std::pair<int, int>> queue;  // (weight, −group): ties go to the first group
  for (int g = 0; g < count; ++g) queue.emplace(0, -g);
  std::vector<int> visit;
  visit.reserve(adjacent.size());
  while (!queue.empty()) {
    const auto [w, minus_g] = queue.top();
    queue.pop();
    const auto g = static_cast<size_t>(-minus_g);
    if (visited[g] || w != weight[g]) continue;  // a stale entry
    visited[g] = 1;
    visit.push_back(-minus_g);
    for (const int u : adjacent[g]) {
      if (visited[static_cast<size_t>(u)]) continue;
      queue.emplace(++weight[static_cast<size_t>(u)], -u);
    }
  }
  std::reverse(visit.begin(), visit.end());
  return visit;
}

// y = X y for the m × m block X (zero above its diagonal, as every diagonal block is: the full
// product, unrolled, is faster than skipping the zeros).
template <int M>
void MultiplyInPlace(const double* X, int m, double* y, double* scratch) {
  const int rows = M == Eigen::Dynamic ? m : M;
  internal::Sums<M> sum(scratch);
  for (int r = 0; r < rows; ++r) sum[r] = 0.0;
  for (int c = 0; c < rows; ++c) {
    const double y_c = y[c];
    for (int r = 0; r < rows; ++r) sum[r] += X[r + rows * c] * y_c;
  }
  for (int r = 0; r < rows; ++r) y[r] = sum[r];
}

// y = Xᵀ y.
template <int M>
void MultiplyTransposedInPlace(const double* X, int m, double* y, double* scratch) {
  const int rows = M == Eigen::Dynamic ? m : M;
  internal::Sums<M> sum(scratch);
  for (int c = 0; c < rows; ++c) {
    double dot = 0.0;
    for (int r = 0; r < rows; ++r) dot += X[r + rows * c] * y[r];
    sum[c] = dot;
  }
  for (int r = 0; r < rows; ++r) y[r] = sum[r];
}

}  // namespace

bool BlockTreeCholesky::Analyze(int n, const std::vector<int>& col_ptr,
                                const std::vector<int>& row_index,
                                const std::vector<int>& row_group,
                                const std::vector<int>& group_class,
                                std::vector<int>* storage_index) {
  ORTHODYN_DEMAND(static_cast<int>(col_ptr.size()) == n + 1);
  ORTHODYN_DEMAND(static_cast<int>(row_group.size()) == n);
  int num_groups = 0;
  for (const int g : row_group) num_groups = std::max(num_groups, g + 1);
  ORTHODYN_DEMAND(group_class.empty() || static_cast<int>(group_class.size()) >= num_groups);
  const auto G = static_cast<size_t>(num_groups);
  std::vector<int> first(G, -1), rows(G, 0);
  for (int r = 0; r < n; ++r) {
    const auto g = static_cast<size_t>(row_group[static_cast<size_t>(r)]);
    if (first[g] < 0) first[g] = r;
    if (first[g] + rows[g] != r) return false;  // not contiguous
    ++rows[g];
  }

  std::vector<std::set<int>> group_adjacent(G);
  for (int c = 0; c < n; ++c) {
    for (int k = col_ptr[static_cast<size_t>(c)]; k < col_ptr[static_cast<size_t>(c) + 1]; ++k) {
      const int a = row_group[static_cast<size_t>(row_index[static_cast<size_t>(k)])];
      const int b = row_group[static_cast<size_t>(c)];
      if (a == b) continue;
      group_adjacent[static_cast<size_t>(a)].insert(b);
      group_adjacent[static_cast<size_t>(b)].insert(a);
    }
  }

  // Nodes: the groups of one class that have the same closed neighbourhood (each is the other's
  // neighbour, and they have the same others), so that eliminating them together makes no fill
  // that eliminating them one after the other would not; groups without rows have none.
  std::map<std::pair<int, std::vector<int>>, int> node_of_key;
  std::vector<int> node_of(G, -1);
  std::vector<std::vector<int>> members;
  for (size_t g = 0; g < G; ++g) {
    if (rows[g] == 0) continue;
    std::vector<int> closed(group_adjacent[g].begin(), group_adjacent[g].end());
    closed.insert(std::lower_bound(closed.begin(), closed.end(), static_cast<int>(g)),
                  static_cast<int>(g));
    const int group_class_g = group_class.empty() ? -1 - static_cast<int>(g) : group_class[g];
    const auto [it, added] = node_of_key.emplace(std::make_pair(group_class_g, std::move(closed)),
                                                 static_cast<int>(members.size()));
    if (added) members.emplace_back();
    node_of[g] = it->second;
    members[static_cast<size_t>(it->second)].push_back(static_cast<int>(g));
  }
  // Each node's rows are its groups' in their order, nodes in the order of their first rows; so
  // without merged groups every row keeps its number, and a diagonal entry below the diagonal in
  // the pattern stays below it in the node's block.
  const auto num_nodes = members.size();
  for (std::vector<int>& m : members) {
    std::sort(m.begin(), m.end(), [&](int a, int b) {
      return first[static_cast<size_t>(a)] < first[static_cast<size_t>(b)];
    });
  }
  std::vector<int> by_first(num_nodes);
  for (size_t v = 0; v < num_nodes; ++v) by_first[v] = static_cast<int>(v);
  std::sort(by_first.begin(), by_first.end(), [&](int a, int b) {
    return first[static_cast<size_t>(members[static_cast<size_t>(a)].front())] <
           first[static_cast<size_t>(members[static_cast<size_t>(b)].front())];
  });
  std::vector<int> node_first(num_nodes), node_rows(num_nodes, 0),
      position_of_row(static_cast<size_t>(n), -1);
  int next_row = 0;
  for (const int v : by_first) {
    node_first[static_cast<size_t>(v)] = next_row;
    for (const int g : members[static_cast<size_t>(v)]) {
      for (int r = 0; r < rows[static_cast<size_t>(g)]; ++r) {
        position_of_row[static_cast<size_t>(first[static_cast<size_t>(g)] + r)] = next_row++;
      }
      node_rows[static_cast<size_t>(v)] += rows[static_cast<size_t>(g)];
    }
  }

  std::vector<std::vector<int>> adjacent(num_nodes);
  std::unordered_map<std::int64_t, int> edge_block;
  for (size_t g = 0; g < G; ++g) {
    for (const int u : group_adjacent[g]) {
      const int a = node_of[g], b = node_of[static_cast<size_t>(u)];
      if (a != b && edge_block.emplace(PairKey(a, b), -1).second) {
        adjacent[static_cast<size_t>(a)].push_back(b);
        adjacent[static_cast<size_t>(b)].push_back(a);
      }
    }
  }
  const std::vector<int> order = MaximumCardinalityOrder(adjacent);
  std::vector<int> position(num_nodes);
  for (size_t p = 0; p < num_nodes; ++p) {
    position[static_cast<size_t>(order[p])] = static_cast<int>(p);
  }

  // Each node's later neighbours in elimination order, and the blocks laid out in that order:
  // a node's diagonal block, then its blocks with those neighbours ((its rows) × (theirs)).
  std::vector<std::vector<int>> later(num_nodes);
  for (size_t v = 0; v < num_nodes; ++v) {
    for (const int u : adjacent[v]) {
      if (position[static_cast<size_t>(u)] > position[v]) later[v].push_back(u);
    }
    std::sort(later[v].begin(), later[v].end(), [&](int a, int b) {
      return position[static_cast<size_t>(a)] < position[static_cast<size_t>(b)];
    });
  }
  std::vector<Block> blocks;
  std::vector<int> diagonal_block(num_nodes);
  int storage = 0;
  auto add_block = [&](int r, int c) {
    blocks.push_back({storage, r, c});
    storage += r * c;
    return static_cast<int>(blocks.size()) - 1;
  };
  for (const int k : order) {
    const auto uk = static_cast<size_t>(k);
    diagonal_block[uk] = add_block(node_rows[uk], node_rows[uk]);
    for (const int i : later[uk]) {
      edge_block[PairKey(k, i)] = add_block(node_rows[uk], node_rows[static_cast<size_t>(i)]);
    }
  }
  auto find_block = [&](int a, int b) {
    const auto it = edge_block.find(PairKey(a, b));
    return it == edge_block.end() ? -1 : it->second;
  };

  std::vector<Group> groups;
  std::vector<Neighbor> neighbors;
  std::vector<Update> updates;
  for (const int k : order) {
    const std::vector<int>& after = later[static_cast<size_t>(k)];
    Group group;
    group.first_row = node_first[static_cast<size_t>(k)];
    group.rows = node_rows[static_cast<size_t>(k)];
    group.diagonal_block = diagonal_block[static_cast<size_t>(k)];
    group.first_neighbor = static_cast<int>(neighbors.size());
    for (const int i : after)
      neighbors.push_back({node_first[static_cast<size_t>(i)], find_block(k, i)});
    group.end_neighbor = static_cast<int>(neighbors.size());
    group.first_update = static_cast<int>(updates.size());
    for (size_t x = 0; x < after.size(); ++x) {
      for (size_t y = x; y < after.size(); ++y) {
        const int a = after[x], b = after[y];
        const int target = a == b ? diagonal_block[static_cast<size_t>(a)] : find_block(a, b);
        if (target < 0) return false;  // fill: the group graph is not chordal
        updates.push_back({find_block(k, a), find_block(k, b), target, a == b});
      }
    }
    group.end_update = static_cast<int>(updates.size());
    groups.push_back(group);
  }

  std::vector<int> a_to_storage(row_index.size());
  for (int c = 0; c < n; ++c) {
    for (int k = col_ptr[static_cast<size_t>(c)]; k < col_ptr[static_cast<size_t>(c) + 1]; ++k) {
      const int r = row_index[static_cast<size_t>(k)];
      const auto vr =
          static_cast<size_t>(node_of[static_cast<size_t>(row_group[static_cast<size_t>(r)])]);
      const auto vc =
          static_cast<size_t>(node_of[static_cast<size_t>(row_group[static_cast<size_t>(c)])]);
      const int lr = position_of_row[static_cast<size_t>(r)] - node_first[vr];
      const int lc = position_of_row[static_cast<size_t>(c)] - node_first[vc];
      int place;
      if (vr == vc) {
        const Block& d = blocks[static_cast<size_t>(diagonal_block[vr])];
        place = d.offset + lr + d.rows * lc;
      } else {
        const Block& e =
            blocks[static_cast<size_t>(find_block(static_cast<int>(vr), static_cast<int>(vc)))];
        place =
            position[vr] < position[vc] ? e.offset + lr + e.rows * lc : e.offset + lc + e.rows * lr;
      }
      a_to_storage[static_cast<size_t>(k)] = place;
    }
  }

  n_ = n;
  groups_ = std::move(groups);
  neighbors_ = std::move(neighbors);
  updates_ = std::move(updates);
  blocks_ = std::move(blocks);
  storage_.assign(static_cast<size_t>(storage), 0.0);
  *storage_index = std::move(a_to_storage);
  bool renumbered = false;
  for (int r = 0; r < n; ++r)
    renumbered = renumbered || position_of_row[static_cast<size_t>(r)] != r;
  position_of_row_.clear();
  row_at_position_.clear();
  if (renumbered) {
    position_of_row_ = position_of_row;
    row_at_position_.assign(static_cast<size_t>(n), 0);
    for (int r = 0; r < n; ++r)
      row_at_position_[static_cast<size_t>(position_of_row[static_cast<size_t>(r)])] = r;
  }
  work_.assign(static_cast<size_t>(n), 0.0);
  scratch_.assign(node_rows.empty()
                      ? 0
                      : static_cast<size_t>(*std::max_element(node_rows.begin(), node_rows.end())),
                  0.0);
  ++num_analyses_;
  return true;
}

void BlockTreeCholesky::ScaleSymmetric(const double* scale_by_row) {
  const double* scale = scale_by_row;
  if (!position_of_row_.empty()) {
    for (int r = 0; r < n_; ++r)
      work_[static_cast<size_t>(position_of_row_[static_cast<size_t>(r)])] = scale_by_row[r];
    scale = work_.data();
  }
  double* __restrict storage = storage_.data();
  for (const Group& group : groups_) {
    const int m = group.rows;
    const double* s_k = scale + group.first_row;
    double* D = storage + blocks_[static_cast<size_t>(group.diagonal_block)].offset;
    for (int c = 0; c < m; ++c) {
      for (int r = c; r < m; ++r) D[r + m * c] *= s_k[r] * s_k[c];
    }
    for (int q = group.first_neighbor; q < group.end_neighbor; ++q) {
      const Neighbor& nb = neighbors_[static_cast<size_t>(q)];
      const Block& w = blocks_[static_cast<size_t>(nb.block)];
      const double* s_i = scale + nb.first_row;
      double* W = storage + w.offset;
      for (int c = 0; c < w.cols; ++c) {
        for (int r = 0; r < m; ++r) W[r + m * c] *= s_k[r] * s_i[c];
      }
    }
  }
}

FactorStatus BlockTreeCholesky::Factorize() {
  ++num_factorizations_;
  double* __restrict storage = storage_.data();
  FactorStatus status;
  for (const Group& group : groups_) {
    internal::WithRowCount(group.rows, [&](auto fixed_rows) {
      constexpr int M = decltype(fixed_rows)::value;
      const int m = group.rows;
      double* L_inverse = storage + blocks_[static_cast<size_t>(group.diagonal_block)].offset;
      int failed_column = 0;
      double failed_pivot = 0.0;
      if (!internal::InvertCholeskyFactor<M>(L_inverse, m, scratch_.data(), &failed_column,
                                             &failed_pivot)) {
        status.ok = false;
        status.singular = std::isfinite(failed_pivot);
        status.failed_row = RowAt(group.first_row + failed_column);
        status.message = std::isfinite(failed_pivot)
                             ? "matrix not positive definite"
                             : fmt::format("pivot {} is not finite", failed_pivot);
        return;
      }
      // L_ikᵀ = L_kk⁻¹ S_ki for each later group i, column by column
      for (int q = group.first_neighbor; q < group.end_neighbor; ++q) {
        const Block& w = blocks_[static_cast<size_t>(neighbors_[static_cast<size_t>(q)].block)];
        for (int c = 0; c < w.cols; ++c) {
          MultiplyInPlace<M>(L_inverse, m, storage + w.offset + m * c, scratch_.data());
        }
      }
      // S_ab −= L_ak L_bkᵀ for each pair of later groups
      for (int q = group.first_update; q < group.end_update; ++q) {
        const Update& u = updates_[static_cast<size_t>(q)];
        const Block& wa = blocks_[static_cast<size_t>(u.block_a)];
        const Block& wb = blocks_[static_cast<size_t>(u.block_b)];
        const Block& t = blocks_[static_cast<size_t>(u.target)];
        const double* __restrict A = storage + wa.offset;
        const double* __restrict B = storage + wb.offset;
        double* __restrict T = storage + t.offset;
        const int rows = M == Eigen::Dynamic ? m : M;
        for (int cb = 0; cb < wb.cols; ++cb) {
          const double* b_col = B + rows * cb;
          for (int ra = u.diagonal ? cb : 0; ra < wa.cols; ++ra) {
            const double* a_col = A + rows * ra;
            double sum = 0.0;
            for (int r = 0; r < rows; ++r) sum += a_col[r] * b_col[r];
            T[ra + t.rows * cb] -= sum;
          }
        }
      }
    });
    if (!status.ok) return status;
  }
  return status;
}

FactorStatus BlockTreeCholesky::Solve(const double* b, double* x) {
  double* __restrict y = work_.data();
  double* __restrict scratch = scratch_.data();
  const double* __restrict storage = storage_.data();
  if (position_of_row_.empty()) {
    std::copy(b, b + n_, y);
  } else {
    for (int r = 0; r < n_; ++r) y[position_of_row_[static_cast<size_t>(r)]] = b[r];
  }
  for (const Group& group : groups_) {  // L z = b
    internal::WithRowCount(group.rows, [&](auto fixed_rows) {
      constexpr int M = decltype(fixed_rows)::value;
      const int m = group.rows;
      const int rows = M == Eigen::Dynamic ? m : M;
      double* y_k = y + group.first_row;
      MultiplyInPlace<M>(storage + blocks_[static_cast<size_t>(group.diagonal_block)].offset, m,
                         y_k, scratch);
      for (int q = group.first_neighbor; q < group.end_neighbor; ++q) {
        const Neighbor& nb = neighbors_[static_cast<size_t>(q)];
        const Block& w = blocks_[static_cast<size_t>(nb.block)];
        double* y_i = y + nb.first_row;
        for (int c = 0; c < w.cols; ++c) {
          const double* column = storage + w.offset + rows * c;
          double sum = 0.0;
          for (int r = 0; r < rows; ++r) sum += column[r] * y_k[r];
          y_i[c] -= sum;
        }
      }
    });
  }
  for (auto group = groups_.rbegin(); group != groups_.rend(); ++group) {  // Lᵀ x = z
    internal::WithRowCount(group->rows, [&](auto fixed_rows) {
      constexpr int M = decltype(fixed_rows)::value;
      const int m = group->rows;
      const int rows = M == Eigen::Dynamic ? m : M;
      double* y_k = y + group->first_row;
      internal::Sums<M> sum(scratch);
      for (int r = 0; r < rows; ++r) sum[r] = y_k[r];
      for (int q = group->first_neighbor; q < group->end_neighbor; ++q) {
        const Neighbor& nb = neighbors_[static_cast<size_t>(q)];
        const Block& w = blocks_[static_cast<size_t>(nb.block)];
        const double* x_i = y + nb.first_row;
        for (int c = 0; c < w.cols; ++c) {
          const double* column = storage + w.offset + rows * c;
          const double x_c = x_i[c];
          for (int r = 0; r < rows; ++r) sum[r] -= column[r] * x_c;
        }
      }
      for (int r = 0; r < rows; ++r) y_k[r] = sum[r];
      MultiplyTransposedInPlace<M>(
          storage + blocks_[static_cast<size_t>(group->diagonal_block)].offset, m, y_k, scratch);
    });
  }
  if (position_of_row_.empty()) {
    std::copy(y, y + n_, x);
  } else {
    for (int r = 0; r < n_; ++r) x[r] = y[position_of_row_[static_cast<size_t>(r)]];
  }
  return FactorStatus{};
}

void BlockTreeCholesky::PivotsByRow(double* d) const {
  for (const Group& group : groups_) {
    const double* L_inverse =
        storage_.data() + blocks_[static_cast<size_t>(group.diagonal_block)].offset;
    for (int c = 0; c < group.rows; ++c) {
      const double inverse_l_cc = L_inverse[c + group.rows * c];
      d[RowAt(group.first_row + c)] = 1.0 / (inverse_l_cc * inverse_l_cc);
    }
  }
}

}  // namespace orthodyn
