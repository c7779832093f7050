#include "orthodyn/core/joint.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "orthodyn/core/error.h"

namespace orthodyn {

Joint::Joint(JointSpec spec) : spec_(std::move(spec)) {}
Joint::~Joint() = default;

void Joint::CalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const {
  ORTHODYN_DEMAND(phi.size() == num_rows());
  DoCalcResidual(in, phi);
}

void Joint::CalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const {
  ORTHODYN_DEMAND(G.rows() == num_rows() && G.cols() == kBodyCoords * num_bodies());
  DoCalcJacobian(in, G);
}

void Joint::CalcNu(const JointInput& in, Eigen::Ref<Eigen::VectorXd> nu) const {
  ORTHODYN_DEMAND(nu.size() == num_rows());
  DoCalcNu(in, nu);
}

void Joint::CalcGamma(const JointInput& in, Eigen::Ref<Eigen::VectorXd> gamma) const {
  ORTHODYN_DEMAND(gamma.size() == num_rows() && in.xdot != nullptr);
  DoCalcGamma(in, gamma);
}

void Joint::AddHessianContraction(const JointInput& in, Eigen::Ref<const Eigen::VectorXd> mu,
                                  Eigen::Ref<Eigen::MatrixXd> H) const {
  ORTHODYN_DEMAND(mu.size() == num_rows());
  ORTHODYN_DEMAND(H.rows() == kBodyCoords * num_bodies() && H.cols() == H.rows());
  DoAddHessianContraction(in, mu, H);
}

void Joint::CalcPositions(const JointInput& in, Eigen::Ref<Eigen::VectorXd> q) const {
  ORTHODYN_DEMAND(q.size() == num_positions());
  if (num_positions() == 0) return;
  DoCalcPositions(in, q);
  if (in.reference_positions == nullptr || position_slot_ < 0) return;
  const double* reference = in.reference_positions + position_slot_;
  for (int k = 0; k < num_positions(); ++k) {
    if (IsAngle(k)) q(k) = UnwrapAngle(q(k), reference[k]);
  }
}

double UnwrapAngle(double a, double reference) {
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  return a + kTwoPi * std::nearbyint((reference - a) / kTwoPi);
}

void Joint::CalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const {
  ORTHODYN_DEMAND(V.rows() == num_velocities() && V.cols() == kBodyCoords * num_bodies());
  if (num_velocities() > 0) DoCalcVelocityMap(in, V);
}

void Joint::CalcVelocityMapBias(const JointInput& in, Eigen::Ref<Eigen::VectorXd> bias) const {
  ORTHODYN_DEMAND(bias.size() == num_velocities() && in.xdot != nullptr);
  if (num_velocities() > 0) DoCalcVelocityMapBias(in, bias);
}

void Joint::CalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q, Mat34* X_JpJc) const {
  ORTHODYN_DEMAND(q.size() == num_positions() && X_JpJc != nullptr);
  DoCalcRelativePose(q, X_JpJc);
}

void Joint::CalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd> q,
                                 Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                                 Vec3* pdot_rel) const {
  ORTHODYN_DEMAND(q.size() == num_positions() && v.size() == num_velocities());
  DoCalcRelativeVelocity(q, v, omega_rel, pdot_rel);
}

namespace {
[[noreturn]] void NoCoordinates(const Joint& joint, const char* what) {
  throw std::logic_error(fmt::format("joint '{}' (type '{}') has no joint coordinates ({})",
                                     joint.name(), joint.type_name(), what));
}
}  // namespace

void Joint::DoCalcPositions(const JointInput&, Eigen::Ref<Eigen::VectorXd>) const {
  NoCoordinates(*this, "positions");
}
void Joint::DoCalcVelocityMap(const JointInput&, Eigen::Ref<Eigen::MatrixXd>) const {
  NoCoordinates(*this, "velocity map");
}
void Joint::DoCalcVelocityMapBias(const JointInput&, Eigen::Ref<Eigen::VectorXd>) const {
  NoCoordinates(*this, "velocity map bias");
}
void Joint::DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd>, Mat34*) const {
  NoCoordinates(*this, "relative pose");
}
void Joint::DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd>,
                                   Eigen::Ref<const Eigen::VectorXd>, Vec3*, Vec3*) const {
  NoCoordinates(*this, "relative velocity");
}

void Joint::DoCalcNu(const JointInput&, Eigen::Ref<Eigen::VectorXd> nu) const { nu.setZero(); }

void Joint::DoAddHessianContraction(const JointInput& in, Eigen::Ref<const Eigen::VectorXd> mu,
                                    Eigen::Ref<Eigen::MatrixXd> H) const {
  // Room on the stack for what a joint's Jacobian can be here: a coupling of two two-body
  // joints has 4 bodies.
  constexpr int kMaxBodies = 4;
  constexpr int kMaxRows = 6;
  const int nb = num_bodies();
  const int m = num_rows();
  if (nb > kMaxBodies || m > kMaxRows) {
    throw std::logic_error(fmt::format(
        "joint '{}' (type '{}') does not provide its Hessian, and with {} rows on {} bodies it is "
        "larger than its differences are formed for ({} rows on {} bodies)",
        name(), type_name(), m, nb, kMaxRows, kMaxBodies));
  }
  Eigen::Matrix<double, kBodyCoords, Eigen::Dynamic, 0, kBodyCoords, kMaxBodies> X(kBodyCoords, nb);
  std::array<const double*, kMaxBodies> pointers{};
  for (int k = 0; k < nb; ++k) {
    X.col(k) = Eigen::Map<const Vec12>(in.x[k]);
    pointers[static_cast<size_t>(k)] = X.col(k).data();
  }
  JointInput shifted = in;
  shifted.x = pointers.data();
  using Jacobian =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kBodyCoords * kMaxBodies>;
  Jacobian plus(m, kBodyCoords * nb), minus(m, kBodyCoords * nb);
  // Central differences of Gᵀμ: at δ = ε^(1/3) max(1, |x|) the truncation, O(δ²), and the
  // rounding, O(ε/δ), balance at about ε^(2/3) relative, which keeps Newton quadratic to that
  // level and fast below it.
  const double cbrt_epsilon = std::cbrt(std::numeric_limits<double>::epsilon());
  for (int k = 0; k < nb; ++k) {
    if (bodies()[static_cast<size_t>(k)] == kWorld) continue;  // fixed: no motion to follow
    for (int c = 0; c < kBodyCoords; ++c) {
      double& coordinate = X(c, k);
      const double original = coordinate;
      const double delta = cbrt_epsilon * std::max(1.0, std::abs(original));
      coordinate = original + delta;
      DoCalcJacobian(shifted, plus);
      coordinate = original - delta;
      DoCalcJacobian(shifted, minus);
      coordinate = original;
      H.col(kBodyCoords * k + c).noalias() += (plus - minus).transpose() * mu / (2.0 * delta);
    }
  }
}

}  // namespace orthodyn
