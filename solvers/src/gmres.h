#pragma once

#include <Eigen/Core>
#include <cmath>

namespace orthodyn::internal {

/// GMRES (Saad & Schultz 1986) for A w = b with A given by its action, from w = 0, in a Krylov
/// space of at most `max_dim` vectors without restarts. Its buffers are sized once, so a solve
/// allocates nothing. For operators close to the identity, which converge in a few vectors.
class Gmres {
 public:
  Gmres() = default;
  Gmres(Eigen::Index n, int max_dim)
      : V_(Eigen::MatrixXd::Zero(n, max_dim + 1)),
        H_(Eigen::MatrixXd::Zero(max_dim + 1, max_dim)),
        cs_(Eigen::VectorXd::Zero(max_dim)),
        sn_(Eigen::VectorXd::Zero(max_dim)),
        g_(Eigen::VectorXd::Zero(max_dim + 1)),
        y_(Eigen::VectorXd::Zero(max_dim)),
        av_(Eigen::VectorXd::Zero(n)) {}

  /// Stops when ‖b − A w‖₂ ≤ `tolerance` (absolute) or the space is full; returns the number of
  /// products with A. `apply(v, &out)` sets out = A v (out sized n).
  template <typename Apply>
  int Solve(Apply&& apply, const Eigen::VectorXd& b, double tolerance, Eigen::VectorXd* w) {
    const int max_dim = static_cast<int>(H_.cols());
    w->setZero();
    const double beta = b.norm();
    if (!(beta > tolerance)) return 0;
    V_.col(0) = b / beta;
    g_.setZero();
    g_(0) = beta;
    int k = 0;
    while (k < max_dim) {
      apply(V_.col(k), &av_);
      for (int i = 0; i <= k; ++i) {  // modified Gram–Schmidt
        H_(i, k) = V_.col(i).dot(av_);
        av_.noalias() -= H_(i, k) * V_.col(i);
      }
      const double next = av_.norm();
      H_(k + 1, k) = next;
      if (next > 0.0) V_.col(k + 1) = av_ / next;
      for (int i = 0; i < k; ++i) {  // the earlier rotations, on the new column
        const double upper = cs_(i) * H_(i, k) + sn_(i) * H_(i + 1, k);
        H_(i + 1, k) = -sn_(i) * H_(i, k) + cs_(i) * H_(i + 1, k);
        H_(i, k) = upper;
      }
      const double r = std::hypot(H_(k, k), H_(k + 1, k));
      if (!(r > 0.0)) break;  // A is singular on the space: keep the solution so far
      cs_(k) = H_(k, k) / r;
      sn_(k) = H_(k + 1, k) / r;
      H_(k, k) = r;
      H_(k + 1, k) = 0.0;
      g_(k + 1) = -sn_(k) * g_(k);
      g_(k) = cs_(k) * g_(k);
      ++k;
      // |g_k| is the residual of the least-squares solution in the space so far; a zero
      // subdiagonal (an invariant space) makes it exact.
      if (std::abs(g_(k)) <= tolerance || !(next > 0.0)) break;
    }
    y_.head(k) = g_.head(k);
    H_.topLeftCorner(k, k).triangularView<Eigen::Upper>().solveInPlace(y_.head(k));
    w->noalias() = V_.leftCols(k) * y_.head(k);
    return k;
  }

 private:
  Eigen::MatrixXd V_;  // the Krylov basis, one column per vector
  Eigen::MatrixXd H_;  // the Hessenberg matrix, reduced to triangular by the rotations
  Eigen::VectorXd cs_, sn_, g_, y_, av_;
};

}  // namespace orthodyn::internal
