#pragma once

// Products of a joint's per-body column block with a body's vector, for the few rows a joint has:
// Eigen's dynamic-size matrix–vector product dispatches to a blocked kernel whose setup costs more
// than the handful of multiplications in such a block.

#include <Eigen/Core>

namespace orthodyn::internal {

/// out −= M(:, first .. first + K) v for a column-major M.
template <int K, typename Matrix>
inline void SubtractColumnBlockTimes(const Matrix& M, Eigen::Index first, const double* v,
                                     double* out) {
  const Eigen::Index m = M.rows();
  const double* block = M.data() + m * first;
  for (int k = 0; k < K; ++k) {
    const double vk = v[k];
    const double* column = block + m * k;
    for (Eigen::Index r = 0; r < m; ++r) out[r] -= column[r] * vk;
  }
}

/// out += M(first .. first + K, :) w for a column-major M.
template <int K, typename Matrix>
inline void AddRowBlockTimes(const Matrix& M, Eigen::Index first, const double* w, double* out) {
  const Eigen::Index stride = M.rows();
  const double* block = M.data() + first;
  for (Eigen::Index c = 0; c < M.cols(); ++c) {
    const double wc = w[c];
    const double* column = block + stride * c;
    for (int k = 0; k < K; ++k) out[k] += column[k] * wc;
  }
}

}  // namespace orthodyn::internal
