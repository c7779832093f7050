#pragma once

// Products of a joint's per-body column block with a body's vector, for the few rows a joint has:
// Eigen's dynamic-size matrix–vector product dispatches to a blocked kernel whose setup costs more
// than the handful of multiplications in such a block.

#include <Eigen/Core>
#include <cstddef>
#include <type_traits>

namespace orthodyn::internal {

/// Calls f(std::integral_constant<int, M>()) with M = m for the row counts of the built-in joints
/// and compliant rows, and M = Eigen::Dynamic for any other (plugins): with M known, the kernels
/// below unroll.
template <typename F>
inline void WithRowCount(int m, F&& f) {
  switch (m) {
    case 1:
      f(std::integral_constant<int, 1>());
      return;
    case 3:
      f(std::integral_constant<int, 3>());
      return;
    case 4:
      f(std::integral_constant<int, 4>());
      return;
    case 5:
      f(std::integral_constant<int, 5>());
      return;
    case 6:
      f(std::integral_constant<int, 6>());
      return;
    default:
      f(std::integral_constant<int, Eigen::Dynamic>());
  }
}

/// Calls f(rows, k, b) for each slot k of a row group whose body b is not the world (slot_body[k]
/// is −1 there), with `rows` the group's row count as WithRowCount gives it.
template <typename F>
inline void ForEachBodySlot(int rows, const int* slot_body, int num_slots, F&& f) {
  WithRowCount(rows, [&](auto fixed_rows) {
    for (int k = 0; k < num_slots; ++k) {
      if (slot_body[k] >= 0) f(fixed_rows, k, slot_body[k]);
    }
  });
}

/// The m running sums of a kernel over a block of m rows: on the stack (registers, once unrolled)
/// for a fixed M, since sums kept in the output the compiler cannot prove unaliased with the
/// block are stored and reloaded at every term; for M = Eigen::Dynamic in `memory` itself (the
/// output, or scratch of m entries).
template <int M>
struct Sums {
  double value[M];
  explicit Sums(double* /*memory*/) {}
  double& operator[](int r) { return value[r]; }
};
template <>
struct Sums<Eigen::Dynamic> {
  double* value;
  explicit Sums(double* memory) : value(memory) {}
  double& operator[](int r) { return value[r]; }
};

/// out[0 .. m) −= B v for the column-major m × K block B (M = m, or Eigen::Dynamic).
template <int M, int K>
inline void SubtractBlockTimes(const double* B, int m, const double* v, double* out) {
  const int rows = M == Eigen::Dynamic ? m : M;
  Sums<M> sum(out);
  for (int r = 0; r < rows; ++r) sum[r] = out[r];
  for (int k = 0; k < K; ++k) {
    const double vk = v[k];
    const double* column = B + static_cast<std::ptrdiff_t>(rows) * k;
    for (int r = 0; r < rows; ++r) sum[r] -= column[r] * vk;
  }
  for (int r = 0; r < rows; ++r) out[r] = sum[r];
}

/// out[0 .. K) += B w for the K × m block B whose columns are `stride` apart (the sums on the
/// stack, as in Sums).
template <int M, int K>
inline void AddBlockTimes(const double* B, std::ptrdiff_t stride, int m, const double* w,
                          double* out) {
  const int cols = M == Eigen::Dynamic ? m : M;
  double sum[K];
  for (int k = 0; k < K; ++k) sum[k] = out[k];
  for (int c = 0; c < cols; ++c) {
    const double wc = w[c];
    const double* column = B + stride * c;
    for (int k = 0; k < K; ++k) sum[k] += column[k] * wc;
  }
  for (int k = 0; k < K; ++k) out[k] = sum[k];
}

/// out[0 .. K) += Bᵀ w for the column-major m × K block B.
template <int M, int K>
inline void AddTransposedBlockTimes(const double* B, int m, const double* w, double* out) {
  const int rows = M == Eigen::Dynamic ? m : M;
  for (int k = 0; k < K; ++k) {
    const double* column = B + static_cast<std::ptrdiff_t>(rows) * k;
    double sum = 0.0;
    for (int r = 0; r < rows; ++r) sum += column[r] * w[r];
    out[k] += sum;
  }
}

}  // namespace orthodyn::internal
