#include "step_extrapolation.h"

#include <algorithm>
#include <type_traits>
#include <utility>

#include "orthodyn/core/error.h"

namespace orthodyn::internal {
namespace {

// Rows are taken kLanes at a time in Eigen's vector packets, then one by one; the number of
// differences is a template parameter so that the loops over them unroll.
constexpr int kLanes = 4;
template <int L>
using Lanes = Eigen::Array<double, L, 1>;

// ∇ᵏ c_{n+1} = ∇ᵏ⁻¹ c_{n+1} − ∇ᵏ⁻¹ c_n for k < Levels, in place over ∇ᵏ c_n, and the largest
// |∇ᵏ c_{n+1}| so far per lane into largest[k].
template <int Levels, int L>
void PushBlock(const double* point, double* const* differences, Eigen::Index first,
               Lanes<L>* largest) {
  Lanes<L> newer = Eigen::Map<const Lanes<L>>(point + first);
  for (int k = 0; k < Levels; ++k) {
    Eigen::Map<Lanes<L>> d(differences[k] + first);
    const Lanes<L> older = d;
    d = newer;
    largest[k] = largest[k].max(newer.abs());
    newer -= older;
  }
}

template <int Levels>
void PushRows(const double* point, double* const* differences, Eigen::Index rows, double* largest) {
  // per lane in locals, reduced at the end
  Lanes<kLanes> wide[Levels];
  Lanes<1> narrow[Levels];
  for (int k = 0; k < Levels; ++k) {
    wide[k].setZero();
    narrow[k].setZero();
  }
  Eigen::Index i = 0;
  for (; i + kLanes <= rows; i += kLanes) PushBlock<Levels, kLanes>(point, differences, i, wide);
  for (; i < rows; ++i) PushBlock<Levels, 1>(point, differences, i, narrow);
  for (int k = 0; k < Levels; ++k) largest[k] = std::max(wide[k].maxCoeff(), narrow[k](0));
}

// next = Σ_{k < Terms} ∇ᵏ c_n, in one pass.
template <int Terms>
void SumRows(const double* const* differences, Eigen::Index rows, double* next) {
  for (Eigen::Index i = 0; i < rows; ++i) {
    double sum = differences[0][i];
    for (int k = 1; k < Terms; ++k) sum += differences[k][i];
    next[i] = sum;
  }
}

// f(std::integral_constant<int, n>()) for the run-time n in [1, N].
template <typename F, int... I>
void WithCount(int n, F&& f, std::integer_sequence<int, I...>) {
  ((n == I + 1 ? (f(std::integral_constant<int, I + 1>()), 0) : 0), ...);
}

}  // namespace

void StepExtrapolation::Resize(Eigen::Index rows, int max_points) {
  ORTHODYN_DEMAND(max_points >= 2 && max_points <= kMaxPoints);
  max_points_ = max_points;
  for (int k = 0; k < kMaxPoints; ++k) {
    differences_[static_cast<size_t>(k)].setZero(k < max_points ? rows : 0);
  }
  largest_.fill(0.0);
  count_ = 0;
}

void StepExtrapolation::Predict(Eigen::VectorXd* next) const {
  ORTHODYN_DEMAND(next->size() == differences_[0].size());
  if (count_ == 0) {
    next->setZero();
    return;
  }
  // p points miss by about ∇ᵖ c_n; with one point there is no estimate, and c_n is the guess.
  int points = 1;
  for (int p = 2; p < count_; ++p) {
    if (largest_[static_cast<size_t>(p)] < largest_[static_cast<size_t>(points)]) points = p;
  }
  std::array<const double*, kMaxPoints> d{};
  for (int k = 0; k < points; ++k) {
    d[static_cast<size_t>(k)] = differences_[static_cast<size_t>(k)].data();
  }
  WithCount(
      points,
      [&](auto terms) { SumRows<decltype(terms)::value>(d.data(), next->size(), next->data()); },
      std::make_integer_sequence<int, kMaxPoints>());
}

void StepExtrapolation::Push(const Eigen::VectorXd& point) {
  ORTHODYN_DEMAND(point.size() == differences_[0].size());
  const int levels = std::min(count_ + 1, max_points_);
  std::array<double*, kMaxPoints> d{};
  for (int k = 0; k < levels; ++k) {
    d[static_cast<size_t>(k)] = differences_[static_cast<size_t>(k)].data();
  }
  largest_.fill(0.0);
  WithCount(
      levels,
      [&](auto n) {
        PushRows<decltype(n)::value>(point.data(), d.data(), point.size(), largest_.data());
      },
      std::make_integer_sequence<int, kMaxPoints>());
  count_ = levels;
}

}  // namespace orthodyn::internal
