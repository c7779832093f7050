#include "orthodyn/solvers/simplicial_cholesky.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "orthodyn/core/error.h"

namespace orthodyn {

void SimplicialCholesky::Analyze(int n, const std::vector<int>& col_ptr,
                                 const std::vector<int>& row_index,
                                 const std::vector<int>& permutation) {
  ORTHODYN_DEMAND(static_cast<int>(col_ptr.size()) == n + 1);
  ORTHODYN_DEMAND(static_cast<int>(permutation.size()) == n);
  n_ = n;
  const auto un = static_cast<size_t>(n);
  permutation_ = permutation;
  inverse_.assign(un, -1);
  for (int k = 0; k < n; ++k)
    inverse_[static_cast<size_t>(permutation[static_cast<size_t>(k)])] = k;
  ORTHODYN_DEMAND(std::find(inverse_.begin(), inverse_.end(), -1) == inverse_.end());

  // The permuted matrix's lower pattern, column by column.
  std::vector<std::vector<int>> pattern(un);
  for (int c = 0; c < n; ++c) {
    for (int k = col_ptr[static_cast<size_t>(c)]; k < col_ptr[static_cast<size_t>(c) + 1]; ++k) {
      const int pr = inverse_[static_cast<size_t>(row_index[static_cast<size_t>(k)])];
      const int pc = inverse_[static_cast<size_t>(c)];
      pattern[static_cast<size_t>(std::min(pr, pc))].push_back(std::max(pr, pc));
    }
  }
  // Symbolic elimination: column j of L holds A's column j and every child's column below j;
  // the child's parent in the elimination tree is its first off-diagonal row.
  std::vector<std::vector<int>> children(un);
  std::vector<int> merged;
  for (int j = 0; j < n; ++j) {
    std::vector<int>& col = pattern[static_cast<size_t>(j)];
    col.push_back(j);
    for (int child : children[static_cast<size_t>(j)]) {
      const std::vector<int>& c = pattern[static_cast<size_t>(child)];
      col.insert(col.end(), std::upper_bound(c.begin(), c.end(), j), c.end());
    }
    std::sort(col.begin(), col.end());
    col.erase(std::unique(col.begin(), col.end()), col.end());
    if (col.size() > 1) children[static_cast<size_t>(col[1])].push_back(j);
  }
  l_col_ptr_.assign(un + 1, 0);
  for (int j = 0; j < n; ++j) {
    l_col_ptr_[static_cast<size_t>(j) + 1] =
        l_col_ptr_[static_cast<size_t>(j)] +
        static_cast<int>(pattern[static_cast<size_t>(j)].size());
  }
  l_row_.clear();
  for (const std::vector<int>& col : pattern) l_row_.insert(l_row_.end(), col.begin(), col.end());
  l_values_.assign(l_row_.size(), 0.0);

  auto place = [&](int row, int col) {
    const auto begin = l_row_.begin() + l_col_ptr_[static_cast<size_t>(col)];
    const auto end = l_row_.begin() + l_col_ptr_[static_cast<size_t>(col) + 1];
    const auto it = std::lower_bound(begin, end, row);
    ORTHODYN_DEMAND(it != end && *it == row);
    return static_cast<int>(std::distance(l_row_.begin(), it));
  };
  a_values_.assign(row_index.size(), 0.0);
  a_to_l_.resize(row_index.size());
  for (int c = 0; c < n; ++c) {
    for (int k = col_ptr[static_cast<size_t>(c)]; k < col_ptr[static_cast<size_t>(c) + 1]; ++k) {
      const int pr = inverse_[static_cast<size_t>(row_index[static_cast<size_t>(k)])];
      const int pc = inverse_[static_cast<size_t>(c)];
      a_to_l_[static_cast<size_t>(k)] = place(std::max(pr, pc), std::min(pr, pc));
    }
  }
  std::vector<int> count(un, 0);
  for (int j = 0; j < n; ++j) {
    for (int q = l_col_ptr_[static_cast<size_t>(j)] + 1; q < l_col_ptr_[static_cast<size_t>(j) + 1];
         ++q) {
      ++count[static_cast<size_t>(l_row_[static_cast<size_t>(q)])];
    }
  }
  row_ptr_.assign(un + 1, 0);
  for (int j = 0; j < n; ++j) {
    row_ptr_[static_cast<size_t>(j) + 1] =
        row_ptr_[static_cast<size_t>(j)] + count[static_cast<size_t>(j)];
  }
  row_col_.resize(static_cast<size_t>(row_ptr_.back()));
  row_place_.resize(static_cast<size_t>(row_ptr_.back()));
  std::vector<int> next(row_ptr_.begin(), row_ptr_.end() - 1);
  for (int k = 0; k < n; ++k) {  // columns in order, so each row's list is sorted by column
    for (int q = l_col_ptr_[static_cast<size_t>(k)] + 1; q < l_col_ptr_[static_cast<size_t>(k) + 1];
         ++q) {
      const auto slot =
          static_cast<size_t>(next[static_cast<size_t>(l_row_[static_cast<size_t>(q)])]++);
      row_col_[slot] = k;
      row_place_[slot] = q;
    }
  }
  work_.assign(un, 0.0);
  ++num_analyses_;
}

FactorStatus SimplicialCholesky::Factorize() {
  ++num_factorizations_;
  std::fill(l_values_.begin(), l_values_.end(), 0.0);
  for (size_t k = 0; k < a_values_.size(); ++k)
    l_values_[static_cast<size_t>(a_to_l_[k])] += a_values_[k];
  const int* __restrict Lp = l_col_ptr_.data();
  const int* __restrict Li = l_row_.data();
  double* __restrict Lx = l_values_.data();
  double* __restrict w = work_.data();
  const int* __restrict row_ptr = row_ptr_.data();
  const int* __restrict row_col = row_col_.data();
  const int* __restrict row_place = row_place_.data();
  FactorStatus status;
  for (int j = 0; j < n_; ++j) {
    const int begin = Lp[j], end = Lp[j + 1];
    for (int q = begin; q < end; ++q) w[Li[q]] = Lx[q];
    for (int r = row_ptr[j]; r < row_ptr[j + 1]; ++r) {
      const int k = row_col[r];
      const int p = row_place[r];
      const double l_jk = Lx[p];
      // Rows of column k from j down are all in column j's pattern (the symbolic closure).
      for (int q = p; q < Lp[k + 1]; ++q) w[Li[q]] -= Lx[q] * l_jk;
    }
    const double pivot = w[j];
    if (!(pivot > 0.0) || !std::isfinite(pivot)) {
      status.ok = false;
      status.singular = std::isfinite(pivot);
      status.failed_row = permutation_[static_cast<size_t>(j)];
      status.message = std::isfinite(pivot) ? "matrix not positive definite"
                                            : fmt::format("pivot {} is not finite", pivot);
      return status;
    }
    const double l_jj = std::sqrt(pivot);
    Lx[begin] = l_jj;
    const double inverse = 1.0 / l_jj;
    for (int q = begin + 1; q < end; ++q) Lx[q] = w[Li[q]] * inverse;
  }
  return status;
}

FactorStatus SimplicialCholesky::Solve(const double* b, double* x) {
  const int* __restrict Lp = l_col_ptr_.data();
  const int* __restrict Li = l_row_.data();
  const double* __restrict Lx = l_values_.data();
  double* __restrict y = work_.data();
  for (int k = 0; k < n_; ++k) y[k] = b[permutation_[static_cast<size_t>(k)]];
  for (int j = 0; j < n_; ++j) {
    const double yj = y[j] / Lx[Lp[j]];
    y[j] = yj;
    for (int q = Lp[j] + 1; q < Lp[j + 1]; ++q) y[Li[q]] -= Lx[q] * yj;
  }
  for (int j = n_ - 1; j >= 0; --j) {
    double yj = y[j];
    for (int q = Lp[j] + 1; q < Lp[j + 1]; ++q) yj -= Lx[q] * y[Li[q]];
    y[j] = yj / Lx[Lp[j]];
  }
  for (int k = 0; k < n_; ++k) x[permutation_[static_cast<size_t>(k)]] = y[k];
  return FactorStatus{};
}

void SimplicialCholesky::PivotsByRow(double* d) const {
  for (int k = 0; k < n_; ++k) {
    const double l_kk = l_values_[static_cast<size_t>(l_col_ptr_[static_cast<size_t>(k)])];
    d[permutation_[static_cast<size_t>(k)]] = l_kk * l_kk;
  }
}

}  // namespace orthodyn
