#include "orthodyn/core/joint_force_elements.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bound_joint_input.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"

namespace orthodyn {
namespace {

void CheckJoint(const Model& model, JointIndex joint, const std::string& element, int expected_nv,
                const char* what) {
  if (!joint.is_valid() || joint.value() >= model.num_joints()) {
    throw ModelError(
        fmt::format("force element '{}': unknown joint index {}", element, joint.value()));
  }
  const Joint& j = model.joint(joint);
  if (j.num_velocities() == 0) {
    throw ModelError(
        fmt::format("force element '{}': joint '{}' (type '{}') has no joint "
                    "coordinates to act on",
                    element, j.name(), j.type_name()));
  }
  if (expected_nv >= 0 && expected_nv != j.num_velocities()) {
    throw ModelError(
        fmt::format("force element '{}': {} has {} entries, joint '{}' has {} "
                    "velocities",
                    element, what, expected_nv, j.name(), j.num_velocities()));
  }
}

void CheckBody(const Model& model, BodyIndex b, const std::string& element) {
  if (b != kWorld && (!b.is_valid() || b.value() >= model.num_bodies())) {
    throw ModelError(fmt::format("force element '{}': unknown body index {}", element, b.value()));
  }
}

void RequireFinite(bool ok, const std::string& element) {
  if (!ok) throw ModelError(fmt::format("force element '{}': a parameter is not finite", element));
}

Vec3 WorldPoint(const State& state, BodyIndex b, const Vec3& p) {
  return b == kWorld ? p : Vec3(state.R(b) * p + state.a(b));
}

Vec3 WorldPointVelocity(const State& state, BodyIndex b, const Vec3& p) {
  return b == kWorld ? Vec3::Zero() : Vec3(state.Xdot(b) * Homogeneous(p));
}

// g = q − q₀ on a joint whose velocities are the rates of its positions, so that ∂g/∂x restricted
// to the joint's admissible motions is its velocity map V: the force Gᵀλ is then Vᵀτ, the effort
// the explicit element applies, with τ = λ. Joints give V only at a point, so the Hessian
// contraction is Joint's default, differences of G = V.
class JointCoordinateRows final : public CompliantRows {
 public:
  JointCoordinateRows(const std::string& element, const Joint& joint, double stiffness,
                      double damping, const Eigen::VectorXd& rest)
      : CompliantRows(element, joint.bodies(), stiffness, damping), joint_(&joint), rest_(rest) {}
  int num_rows() const override { return joint_->num_velocities(); }

 private:
  void DoCalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const override {
    joint_->CalcPositions(in, phi);
    phi -= rest_;
  }
  void DoCalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const override {
    joint_->CalcVelocityMap(in, G);
  }
  // g̈ = V ẍ + V̇ ẋ.
  void DoCalcGamma(const JointInput& in, Eigen::Ref<Eigen::VectorXd> gamma) const override {
    joint_->CalcVelocityMapBias(in, gamma);
    gamma = -gamma;
  }
  const Joint* joint_;
  Eigen::VectorXd rest_;
};

// g = L − L₀ for the line between two body points; ∂L/∂X = n [pᵀ 1] per end (p the point in body
// coordinates, n the unit direction from a to b), negative at a.
class PointDistanceRow final : public CompliantRows {
 public:
  PointDistanceRow(const std::string& element, BodyIndex a, const Vec3& point_a, BodyIndex b,
                   const Vec3& point_b, double stiffness, double damping, double rest_length)
      : CompliantRows(element, {a, b}, stiffness, damping),
        point_a_(point_a),
        point_b_(point_b),
        rest_length_(rest_length) {}
  int num_rows() const override { return 1; }

 private:
  Vec3 Separation(const JointInput& in) const {
    return in.X(1) * Homogeneous(point_b_) - in.X(0) * Homogeneous(point_a_);
  }
  void DoCalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const override {
    phi(0) = Separation(in).norm() - rest_length_;
  }
  void DoCalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const override {
    const Vec3 d = Separation(in);
    const double L = d.norm();
    const Vec3 n = L > 0.0 ? Vec3(d / L) : Vec3::Zero();
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector4d p = Homogeneous(k == 0 ? point_a_ : point_b_);
      const double sign = k == 0 ? -1.0 : 1.0;
      for (int c = 0; c < 4; ++c) {
        G.block<1, 3>(0, kBodyCoords * k + 3 * c) = (sign * p(c)) * n.transpose();
      }
    }
  }
  // With d = J x (J = [−p̄_aᵀ ⊗ I₃, p̄_bᵀ ⊗ I₃], p̄ the homogeneous points), ∇²L = Jᵀ P J with
  // P = (I − n nᵀ) / L; at L = 0 the direction, and with it the curvature, is undefined, as is G.
  void DoAddHessianContraction(const JointInput& in, Eigen::Ref<const Eigen::VectorXd> mu,
                               Eigen::Ref<Eigen::MatrixXd> H) const override {
    const Vec3 d = Separation(in);
    const double L = d.norm();
    if (!(L > 0.0)) return;
    const Vec3 n = d / L;
    const Mat3 P = (mu(0) / L) * (Mat3::Identity() - n * n.transpose());
    const Eigen::Vector4d p[2] = {-Homogeneous(point_a_), Homogeneous(point_b_)};
    for (int k = 0; k < 2; ++k) {
      for (int l = 0; l < 2; ++l) {
        for (int c = 0; c < 4; ++c) {
          for (int e = 0; e < 4; ++e) {
            H.block<3, 3>(kBodyCoords * k + 3 * c, kBodyCoords * l + 3 * e) +=
                (p[k](c) * p[l](e)) * P;
          }
        }
      }
    }
  }
  // L̈ = n·d̈ + (|ḋ|² − (n·ḋ)²) / L.
  void DoCalcGamma(const JointInput& in, Eigen::Ref<Eigen::VectorXd> gamma) const override {
    const Vec3 d = Separation(in);
    const double L = d.norm();
    const Vec3 ddot = in.Xdot(1) * Homogeneous(point_b_) - in.Xdot(0) * Homogeneous(point_a_);
    gamma(0) = L > 0.0 ? -(ddot.squaredNorm() - std::pow(ddot.dot(d) / L, 2)) / L : 0.0;
  }

  Vec3 point_a_, point_b_;
  double rest_length_;
};

}  // namespace

JointEffort::JointEffort(std::string name, JointIndex joint, Eigen::VectorXd tau)
    : ForceElement(std::move(name)), joint_(joint), tau_(std::move(tau)) {
  RequireFinite(tau_.allFinite(), this->name());
}

void JointEffort::CheckModel(const Model& model) const {
  CheckJoint(model, joint_, name(), static_cast<int>(tau_.size()), "the effort");
}

void JointEffort::AddGeneralizedForce(const Model& model, const State& state,
                                      Eigen::Ref<Eigen::VectorXd> f) const {
  const Joint& joint = model.joint(joint_);
  const internal::BoundInput bound(joint, state);
  internal::VelocityMap V(joint.num_velocities(), kBodyCoords * joint.num_bodies());
  joint.CalcVelocityMap(bound.in, V);
  internal::ScatterEffort(joint, V, tau_, f);
}

TabulatedJointEffort::TabulatedJointEffort(std::string name, JointIndex joint,
                                           std::vector<double> times, Eigen::MatrixXd values)
    : ForceElement(std::move(name)),
      joint_(joint),
      times_(std::move(times)),
      values_(std::move(values)) {
  if (times_.empty() || static_cast<Eigen::Index>(times_.size()) != values_.cols()) {
    throw ModelError(fmt::format("force element '{}': {} times for {} samples", this->name(),
                                 times_.size(), values_.cols()));
  }
  for (size_t k = 1; k < times_.size(); ++k) {
    if (!(times_[k] > times_[k - 1])) {
      throw ModelError(
          fmt::format("force element '{}': sample times must increase, got {} after {}",
                      this->name(), times_[k], times_[k - 1]));
    }
  }
  RequireFinite(values_.allFinite(), this->name());
}

void TabulatedJointEffort::CheckModel(const Model& model) const {
  CheckJoint(model, joint_, name(), static_cast<int>(values_.rows()), "each sample");
}

void TabulatedJointEffort::AddGeneralizedForce(const Model& model, const State& state,
                                               Eigen::Ref<Eigen::VectorXd> f) const {
  // τ(t): the interval [t_k, t_k+1] that holds t, found by bisection
  internal::JointVector tau(values_.rows());
  const double t = state.t;
  if (t <= times_.front()) {
    tau = values_.col(0);
  } else if (t >= times_.back()) {
    tau = values_.col(values_.cols() - 1);
  } else {
    const auto upper = std::upper_bound(times_.begin(), times_.end(), t);
    const auto k = static_cast<size_t>(upper - times_.begin()) - 1;
    const double s = (t - times_[k]) / (times_[k + 1] - times_[k]);
    tau = (1.0 - s) * values_.col(static_cast<Eigen::Index>(k)) +
          s * values_.col(static_cast<Eigen::Index>(k) + 1);
  }
  const Joint& joint = model.joint(joint_);
  const internal::BoundInput bound(joint, state);
  internal::VelocityMap V(joint.num_velocities(), kBodyCoords * joint.num_bodies());
  joint.CalcVelocityMap(bound.in, V);
  internal::ScatterEffort(joint, V, tau, f);
}

JointSpringDamper::JointSpringDamper(std::string name, JointIndex joint, double stiffness,
                                     double damping, Eigen::VectorXd rest_position, ForcePath path)
    : ForceElement(std::move(name)),
      joint_(joint),
      stiffness_(stiffness),
      damping_(damping),
      rest_(std::move(rest_position)),
      path_(path) {
  RequireFinite(std::isfinite(stiffness) && std::isfinite(damping) && rest_.allFinite(),
                this->name());
  if (stiffness < 0.0 || damping < 0.0) {
    throw ModelError(
        fmt::format("force element '{}': stiffness and damping must be >= 0, got {} "
                    "and {}",
                    this->name(), stiffness, damping));
  }
}

void JointSpringDamper::CheckModel(const Model& model) const {
  CheckJoint(model, joint_, name(), -1, "");
  const Joint& joint = model.joint(joint_);
  if (joint.num_positions() != joint.num_velocities() || rest_.size() != joint.num_positions()) {
    throw ModelError(fmt::format(
        "force element '{}': joint '{}' has {} positions and {} "
        "velocities; the rest position has {} entries",
        name(), joint.name(), joint.num_positions(), joint.num_velocities(), rest_.size()));
  }
}

void JointSpringDamper::AddGeneralizedForce(const Model& model, const State& state,
                                            Eigen::Ref<Eigen::VectorXd> f) const {
  const Joint& joint = model.joint(joint_);
  const internal::BoundInput bound(joint, state);
  internal::VelocityMap V(joint.num_velocities(), kBodyCoords * joint.num_bodies());
  joint.CalcVelocityMap(bound.in, V);
  internal::JointVector tau = internal::JointVector::Zero(joint.num_velocities());
  if (stiffness_ != 0.0) {
    internal::JointVector q(joint.num_positions());
    joint.CalcPositions(bound.in, q);
    tau.noalias() -= stiffness_ * (q - rest_);
  }
  if (damping_ != 0.0) tau.noalias() -= damping_ * (V * internal::GatherBodies(joint, state.xdot));
  internal::ScatterEffort(joint, V, tau, f);
}

std::unique_ptr<CompliantRows> JointSpringDamper::MakeCompliantRows(const Model& model) const {
  const Joint& joint = model.joint(joint_);
  if (path_ != ForcePath::kCompliant || (stiffness_ == 0.0 && damping_ == 0.0) ||
      !joint.velocities_are_position_rates()) {
    return nullptr;
  }
  return std::make_unique<JointCoordinateRows>(name(), joint, stiffness_, damping_, rest_);
}

double JointSpringDamper::PotentialEnergy(const Model& model, const State& state) const {
  if (stiffness_ == 0.0) return 0.0;
  const Joint& joint = model.joint(joint_);
  const internal::BoundInput bound(joint, state);
  internal::JointVector q(joint.num_positions());
  joint.CalcPositions(bound.in, q);
  return 0.5 * stiffness_ * (q - rest_).squaredNorm();
}

PointSpringDamper::PointSpringDamper(std::string name, BodyIndex body_a, const Vec3& point_a,
                                     BodyIndex body_b, const Vec3& point_b, double stiffness,
                                     double damping, double rest_length, ForcePath path)
    : ForceElement(std::move(name)),
      body_a_(body_a),
      body_b_(body_b),
      point_a_(point_a),
      point_b_(point_b),
      stiffness_(stiffness),
      damping_(damping),
      rest_length_(rest_length),
      path_(path) {
  RequireFinite(point_a.allFinite() && point_b.allFinite() && std::isfinite(stiffness) &&
                    std::isfinite(damping) && std::isfinite(rest_length),
                this->name());
  if (stiffness < 0.0 || damping < 0.0 || rest_length < 0.0) {
    throw ModelError(
        fmt::format("force element '{}': stiffness, damping and rest length must be "
                    ">= 0, got {}, {} and {}",
                    this->name(), stiffness, damping, rest_length));
  }
  if (body_a == body_b) {
    throw ModelError(fmt::format("force element '{}': both ends on the same body", this->name()));
  }
}

void PointSpringDamper::CheckModel(const Model& model) const {
  CheckBody(model, body_a_, name());
  CheckBody(model, body_b_, name());
}

void PointSpringDamper::AddGeneralizedForce(const Model&, const State& state,
                                            Eigen::Ref<Eigen::VectorXd> f) const {
  const Vec3 d = WorldPoint(state, body_b_, point_b_) - WorldPoint(state, body_a_, point_a_);
  const double L = d.norm();
  // At zero length the direction is undefined; a spring at rest length 0 exerts k d there.
  const Vec3 n = L > 0.0 ? Vec3(d / L) : Vec3::Zero();
  const Vec3 ddot =
      WorldPointVelocity(state, body_b_, point_b_) - WorldPointVelocity(state, body_a_, point_a_);
  const double tension =
      stiffness_ * (L - rest_length_) + damping_ * n.dot(ddot);  // > 0 pulls the ends together
  const Vec3 force_on_b = L > 0.0 ? Vec3(-tension * n) : Vec3(-stiffness_ * d);
  if (body_a_ != kWorld) {
    Eigen::Map<Mat34>(f.data() + kBodyCoords * body_a_.value()).noalias() -=
        force_on_b * Homogeneous(point_a_).transpose();
  }
  if (body_b_ != kWorld) {
    Eigen::Map<Mat34>(f.data() + kBodyCoords * body_b_.value()).noalias() +=
        force_on_b * Homogeneous(point_b_).transpose();
  }
}

std::unique_ptr<CompliantRows> PointSpringDamper::MakeCompliantRows(const Model&) const {
  if (path_ != ForcePath::kCompliant || (stiffness_ == 0.0 && damping_ == 0.0)) return nullptr;
  return std::make_unique<PointDistanceRow>(name(), body_a_, point_a_, body_b_, point_b_,
                                            stiffness_, damping_, rest_length_);
}

double PointSpringDamper::PotentialEnergy(const Model&, const State& state) const {
  const double L =
      (WorldPoint(state, body_b_, point_b_) - WorldPoint(state, body_a_, point_a_)).norm();
  return 0.5 * stiffness_ * (L - rest_length_) * (L - rest_length_);
}

}  // namespace orthodyn
