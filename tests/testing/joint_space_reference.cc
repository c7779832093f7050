// Joint-space reference: spatial algebra (Featherstone, "Rigid Body Dynamics Algorithms"), written
// independently of orthodyn. All spatial quantities of body i are in body i's own frame, at its
// origin: motion vectors m = (ω, v_O), force vectors f = (n_O, f).

#include "joint_space_reference.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace orthodyn::testing {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Type = ReferenceJoint::Type;

Mat3 Skew(const Vec3& w) {
  Mat3 S;
  S << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return S;
}

// exp(j(φ)) by Rodrigues' formula, with Taylor series for the coefficients near φ = 0.
Mat3 ExpRotation(const Vec3& phi) {
  const double t2 = phi.squaredNorm();
  double a, b;  // sin θ / θ, (1 − cos θ) / θ²
  if (t2 < 1e-8) {
    a = 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
    b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
  } else {
    const double t = std::sqrt(t2);
    a = std::sin(t) / t;
    b = (1.0 - std::cos(t)) / t2;
  }
  const Mat3 K = Skew(phi);
  return Mat3::Identity() + a * K + b * K * K;
}

// Inverse of the right Jacobian of exp: d/dt exp(j(φ)) = exp(j(φ)) j(ω) ⇔ φ̇ = J_r⁻¹(φ) ω.
// J_r⁻¹(φ) = I + ½ j(φ) + (1/θ² − (1 + cos θ) / (2 θ sin θ)) j(φ)², θ = |φ|; the coefficient is
// 1/θ² − 1 / (2 θ tan(θ/2)), finite at θ = π and singular at θ = 2π.
Mat3 RightJacobianInverse(const Vec3& phi) {
  const double t2 = phi.squaredNorm();
  double c;
  if (t2 < 1e-6) {
    c = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
  } else {
    const double t = std::sqrt(t2);
    c = 1.0 / t2 - 1.0 / (2.0 * t * std::tan(0.5 * t));
  }
  const Mat3 K = Skew(phi);
  return Mat3::Identity() + 0.5 * K + c * K * K;
}

// Motion transform from A coordinates to B coordinates, B having orientation E (B's axes in A) and
// origin r (in A coordinates) relative to A:  ω_B = Eᵀ ω_A, v_B = Eᵀ (v_A + ω_A × r).
Mat6 MotionTransform(const Mat3& E, const Vec3& r) {
  Mat6 X = Mat6::Zero();
  X.topLeftCorner<3, 3>() = E.transpose();
  X.bottomLeftCorner<3, 3>() = -E.transpose() * Skew(r);
  X.bottomRightCorner<3, 3>() = E.transpose();
  return X;
}

// The inverse of MotionTransform(E, r): from B coordinates back to A coordinates.
Mat6 InverseMotionTransform(const Mat3& E, const Vec3& r) {
  Mat6 X = Mat6::Zero();
  X.topLeftCorner<3, 3>() = E;
  X.bottomLeftCorner<3, 3>() = Skew(r) * E;
  X.bottomRightCorner<3, 3>() = E;
  return X;
}

// m× (motion cross product) and m×* = −(m×)ᵀ (force cross product).
Mat6 CrossMotion(const Vec6& m) {
  Mat6 X = Mat6::Zero();
  X.topLeftCorner<3, 3>() = Skew(m.head<3>());
  X.bottomLeftCorner<3, 3>() = Skew(m.tail<3>());
  X.bottomRightCorner<3, 3>() = Skew(m.head<3>());
  return X;
}
Mat6 CrossForce(const Vec6& m) { return -CrossMotion(m).transpose(); }

// Spatial inertia about the body frame origin, in body axes.
Mat6 SpatialInertia(const ReferenceBody& b) {
  const Mat3 C = Skew(b.com);
  Mat6 I;
  I.topLeftCorner<3, 3>() = b.inertia_G + b.mass * C * C.transpose();
  I.topRightCorner<3, 3>() = b.mass * C;
  I.bottomLeftCorner<3, 3>() = b.mass * C.transpose();
  I.bottomRightCorner<3, 3>() = b.mass * Mat3::Identity();
  return I;
}

void PlanarBasis(const Vec3& n, Vec3* e1, Vec3* e2) {
  int k = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(n[i]) < std::abs(n[k])) k = i;
  }
  const Vec3 ek = Vec3::Unit(k);
  *e1 = (ek - n.dot(ek) * n).normalized();
  *e2 = n.cross(*e1);
}

// One joint at (q, v): relative pose of Jc in Jp, motion subspace S and the velocity-product term
// c = Ṡ v (the time derivative of S's coordinates), both in Jc coordinates. The relative spatial
// velocity of Jc with respect to Jp, at Jc's origin and in Jc axes, is S v = (R_relᵀ ω_rel,
// R_relᵀ ṗ_rel). v may be null (then c = 0).
struct JointModel {
  Mat3 R_rel = Mat3::Identity();
  Vec3 p_rel = Vec3::Zero();
  Mat6X S;
  Vec6 c = Vec6::Zero();
};

JointModel EvaluateJoint(const ReferenceJoint& joint, const double* q, const double* v) {
  JointModel m;
  const Vec3& u = joint.axis;
  m.S = Mat6X::Zero(6, ReferenceJointNv(joint.type));
  switch (joint.type) {
    case Type::kRevolute:
      m.R_rel = ExpRotation(q[0] * u);
      m.S.col(0).head<3>() = u;
      break;
    case Type::kPrismatic:
      m.p_rel = q[0] * u;
      m.S.col(0).tail<3>() = u;
      break;
    case Type::kUniversal: {
      // R_rel = Rot(x, q1) Rot(y, q2); R_relᵀ ω_rel = Rot(y, −q2) x q̇1 + y q̇2.
      m.R_rel = ExpRotation(q[0] * Vec3::UnitX()) * ExpRotation(q[1] * Vec3::UnitY());
      const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
      m.S.col(0).head<3>() = Vec3(c2, 0.0, s2);
      m.S.col(1).head<3>() = Vec3::UnitY();
      if (v != nullptr) m.c.head<3>() = Vec3(-s2, 0.0, c2) * v[0] * v[1];
      break;
    }
    case Type::kSpherical:
      m.R_rel = ExpRotation(Vec3(q[0], q[1], q[2]));
      m.S.topRows<3>().setIdentity();
      break;
    case Type::kCylindrical:
      m.R_rel = ExpRotation(q[0] * u);
      m.p_rel = q[1] * u;
      m.S.col(0).head<3>() = u;
      m.S.col(1).tail<3>() = u;
      break;
    case Type::kPlanar: {
      // R_relᵀ ṗ_rel = Rot(u, −q3) (e1 q̇1 + e2 q̇2); its coordinate derivative brings −q̇3 u × (…).
      Vec3 e1, e2;
      PlanarBasis(u, &e1, &e2);
      m.R_rel = ExpRotation(q[2] * u);
      m.p_rel = q[0] * e1 + q[1] * e2;
      const Mat3 Rt = m.R_rel.transpose();
      m.S.col(0).tail<3>() = Rt * e1;
      m.S.col(1).tail<3>() = Rt * e2;
      m.S.col(2).head<3>() = u;
      if (v != nullptr) m.c.tail<3>() = -v[2] * u.cross(Rt * (v[0] * e1 + v[1] * e2));
      break;
    }
    case Type::kWeld:
      break;
    case Type::kFree:
      m.p_rel = Vec3(q[0], q[1], q[2]);
      m.R_rel = ExpRotation(Vec3(q[3], q[4], q[5]));
      m.S.setIdentity();
      break;
  }
  return m;
}

// Per-body kinematics of the whole tree at (q, v).
struct BodyKinematics {
  Mat6 X_up;                // motion transform, parent body coordinates → this body's coordinates
  Mat6X S;                  // motion subspace in body coordinates
  Vec6 c;                   // Ṡ v in body coordinates
  Vec6 vel = Vec6::Zero();  // spatial velocity in body coordinates
  Mat3 R;                   // world pose
  Vec3 a;
};

std::vector<BodyKinematics> Kinematics(const ReferenceTree& tree, const Eigen::VectorXd& q,
                                       const Eigen::VectorXd* v) {
  if (q.size() != tree.nq()) throw std::invalid_argument("ReferenceTree: q has the wrong size");
  if (v != nullptr && v->size() != tree.nv()) {
    throw std::invalid_argument("ReferenceTree: v has the wrong size");
  }
  const int n = tree.num_bodies();
  std::vector<BodyKinematics> k(n);
  for (int i = 0; i < n; ++i) {
    const ReferenceJoint& J = tree.joints()[i];
    const int vo = tree.velocity_offset(i);
    const int nvi = ReferenceJointNv(J.type);
    const JointModel jm = EvaluateJoint(J, q.data() + tree.position_offset(i),
                                        v != nullptr ? v->data() + vo : nullptr);
    // Pose of the child body frame C in the parent body frame P.
    const Mat3 R_PC = J.R_PJ * jm.R_rel * J.R_CJ.transpose();
    const Vec3 r_PC = J.p_PJ + J.R_PJ * jm.p_rel - R_PC * J.p_CJ;
    BodyKinematics& b = k[i];
    b.X_up = MotionTransform(R_PC, r_PC);
    const Mat6 X_C_Jc = InverseMotionTransform(J.R_CJ, J.p_CJ);  // Jc coordinates → C coordinates
    b.S = X_C_Jc * jm.S;
    b.c = X_C_Jc * jm.c;
    if (J.parent < 0) {
      b.R = R_PC;
      b.a = r_PC;
    } else {
      const BodyKinematics& p = k[J.parent];
      b.R = p.R * R_PC;
      b.a = p.a + p.R * r_PC;
    }
    if (v != nullptr) {
      const Vec6 vJ = b.S * v->segment(vo, nvi);
      b.vel = (J.parent < 0 ? Vec6::Zero() : Vec6(b.X_up * k[J.parent].vel)) + vJ;
    }
  }
  return k;
}

}  // namespace

int ReferenceJointNq(ReferenceJoint::Type type) {
  switch (type) {
    case Type::kRevolute:
    case Type::kPrismatic:
      return 1;
    case Type::kUniversal:
    case Type::kCylindrical:
      return 2;
    case Type::kSpherical:
    case Type::kPlanar:
      return 3;
    case Type::kWeld:
      return 0;
    case Type::kFree:
      return 6;
  }
  throw std::invalid_argument("ReferenceJointNq: unknown joint type");
}

int ReferenceJointNv(ReferenceJoint::Type type) { return ReferenceJointNq(type); }

ReferenceTree::ReferenceTree(std::vector<ReferenceJoint> joints, std::vector<ReferenceBody> bodies,
                             Eigen::Vector3d gravity)
    : joints_(std::move(joints)), bodies_(std::move(bodies)), gravity_(std::move(gravity)) {
  if (joints_.size() != bodies_.size()) {
    throw std::invalid_argument("ReferenceTree: one joint per body is needed");
  }
  for (int i = 0; i < static_cast<int>(joints_.size()); ++i) {
    ReferenceJoint& J = joints_[i];
    if (J.parent < -1 || J.parent >= i) {
      throw std::invalid_argument("ReferenceTree: joint " + std::to_string(i) +
                                  " needs -1 <= parent < " + std::to_string(i));
    }
    const bool uses_axis = J.type == Type::kRevolute || J.type == Type::kPrismatic ||
                           J.type == Type::kCylindrical || J.type == Type::kPlanar;
    const double norm = J.axis.norm();
    if (uses_axis && !(norm > 1e-12)) {
      throw std::invalid_argument("ReferenceTree: joint " + std::to_string(i) + " has no axis");
    }
    if (norm > 0.0) J.axis /= norm;
    q_offset_.push_back(nq_);
    v_offset_.push_back(nv_);
    nq_ += ReferenceJointNq(J.type);
    nv_ += ReferenceJointNv(J.type);
  }
}

int ReferenceTree::position_offset(int joint) const { return q_offset_.at(joint); }
int ReferenceTree::velocity_offset(int joint) const { return v_offset_.at(joint); }

Eigen::MatrixXd ReferenceTree::MassMatrix(const Eigen::VectorXd& q) const {
  const std::vector<BodyKinematics> k = Kinematics(*this, q, nullptr);
  const int n = num_bodies();
  // Composite inertias, leaves first.
  std::vector<Mat6> Ic(n);
  for (int i = 0; i < n; ++i) Ic[i] = SpatialInertia(bodies_[i]);
  for (int i = n - 1; i >= 0; --i) {
    const int p = joints_[i].parent;
    if (p >= 0) Ic[p] += k[i].X_up.transpose() * Ic[i] * k[i].X_up;
  }
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nv_, nv_);
  for (int i = 0; i < n; ++i) {
    const int ni = static_cast<int>(k[i].S.cols());
    if (ni == 0) continue;
    Mat6X F = Ic[i] * k[i].S;  // force on the composite of subtree i per unit v_i
    const Eigen::MatrixXd Mii = k[i].S.transpose() * F;
    M.block(v_offset_[i], v_offset_[i], ni, ni) =
        0.5 * (Mii + Mii.transpose());  // exactly symmetric
    int j = i;
    while (joints_[j].parent >= 0) {
      F = k[j].X_up.transpose() * F;  // to the parent's coordinates
      j = joints_[j].parent;
      const int nj = static_cast<int>(k[j].S.cols());
      if (nj == 0) continue;
      const Eigen::MatrixXd Mji = k[j].S.transpose() * F;
      M.block(v_offset_[j], v_offset_[i], nj, ni) = Mji;
      M.block(v_offset_[i], v_offset_[j], ni, nj) = Mji.transpose();
    }
  }
  return M;
}

Eigen::VectorXd ReferenceTree::InverseDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                               const Eigen::VectorXd& vdot) const {
  if (vdot.size() != nv_) throw std::invalid_argument("ReferenceTree: vdot has the wrong size");
  const std::vector<BodyKinematics> k = Kinematics(*this, q, &v);
  const int n = num_bodies();
  // Uniform gravity as a fictitious upward acceleration of the world: a_0 = (0, −g).
  Vec6 a0;
  a0 << Vec3::Zero(), -gravity_;
  std::vector<Vec6> f(n);
  std::vector<Vec6> acc(n);
  for (int i = 0; i < n; ++i) {
    const int p = joints_[i].parent;
    const BodyKinematics& b = k[i];
    const int ni = static_cast<int>(b.S.cols());
    const Vec6 vJ = b.S * v.segment(v_offset_[i], ni);
    acc[i] = b.X_up * (p < 0 ? a0 : acc[p]) + b.S * vdot.segment(v_offset_[i], ni) + b.c +
             CrossMotion(b.vel) * vJ;
    const Mat6 I = SpatialInertia(bodies_[i]);
    f[i] = I * acc[i] + CrossForce(b.vel) * (I * b.vel);
  }
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(nv_);
  for (int i = n - 1; i >= 0; --i) {
    const int ni = static_cast<int>(k[i].S.cols());
    tau.segment(v_offset_[i], ni) = k[i].S.transpose() * f[i];
    const int p = joints_[i].parent;
    if (p >= 0) f[p] += k[i].X_up.transpose() * f[i];
  }
  return tau;
}

Eigen::VectorXd ReferenceTree::Bias(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  Eigen::VectorXd tau = InverseDynamics(q, v, Eigen::VectorXd::Zero(nv_));
  for (int i = 0; i < num_bodies(); ++i) {
    const int ni = ReferenceJointNv(joints_[i].type);
    tau.segment(v_offset_[i], ni) += joints_[i].damping * v.segment(v_offset_[i], ni);
  }
  return tau;
}

Eigen::VectorXd ReferenceTree::Acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                            const Eigen::VectorXd& tau) const {
  if (tau.size() != nv_) throw std::invalid_argument("ReferenceTree: tau has the wrong size");
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(MassMatrix(q));
  return ldlt.solve(tau - Bias(q, v));
}

Eigen::VectorXd ReferenceTree::PositionDerivative(const Eigen::VectorXd& q,
                                                  const Eigen::VectorXd& v) const {
  if (q.size() != nq_ || v.size() != nv_) {
    throw std::invalid_argument("ReferenceTree: q or v has the wrong size");
  }
  Eigen::VectorXd qdot(nq_);
  for (int i = 0; i < num_bodies(); ++i) {
    const int qo = q_offset_[i], vo = v_offset_[i];
    switch (joints_[i].type) {
      case Type::kSpherical:
        qdot.segment<3>(qo) = RightJacobianInverse(q.segment<3>(qo)) * v.segment<3>(vo);
        break;
      case Type::kFree:
        qdot.segment<3>(qo) = ExpRotation(q.segment<3>(qo + 3)) * v.segment<3>(vo + 3);
        qdot.segment<3>(qo + 3) = RightJacobianInverse(q.segment<3>(qo + 3)) * v.segment<3>(vo);
        break;
      default:
        qdot.segment(qo, ReferenceJointNq(joints_[i].type)) =
            v.segment(vo, ReferenceJointNv(joints_[i].type));
        break;
    }
  }
  return qdot;
}

void ReferenceTree::BodyPose(const Eigen::VectorXd& q, int body, Eigen::Matrix3d* R,
                             Eigen::Vector3d* a) const {
  const std::vector<BodyKinematics> k = Kinematics(*this, q, nullptr);
  const BodyKinematics& b = k.at(body);
  *R = b.R;
  *a = b.a;
}

void ReferenceTree::BodyVelocity(const Eigen::VectorXd& q, const Eigen::VectorXd& v, int body,
                                 Eigen::Vector3d* omega_world, Eigen::Vector3d* adot) const {
  const std::vector<BodyKinematics> k = Kinematics(*this, q, &v);
  const BodyKinematics& b = k.at(body);
  *omega_world = b.R * b.vel.head<3>();
  *adot = b.R * b.vel.tail<3>();
}

Eigen::MatrixXd ReferenceTree::BodyJacobian(const Eigen::VectorXd& q, int body) const {
  const std::vector<BodyKinematics> k = Kinematics(*this, q, nullptr);
  const BodyKinematics& target = k.at(body);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, nv_);
  // Joint j's columns move body j (and everything below it) by the spatial velocity S_j in body
  // j's coordinates at its origin; at the target's origin, in world axes: ω = R_j S_ω,
  // v = R_j S_v + ω × (a_target − a_j).
  for (int j = body; j >= 0; j = joints_[j].parent) {
    const BodyKinematics& b = k[j];
    for (int c = 0; c < b.S.cols(); ++c) {
      const Vec3 w = b.R * b.S.col(c).head<3>();
      J.col(v_offset_[j] + c) << w, b.R * b.S.col(c).tail<3>() + w.cross(target.a - b.a);
    }
  }
  return J;
}

bool ReferenceTree::WeldedToWorld(int body) const {
  for (int j = body; j >= 0; j = joints_.at(j).parent) {
    if (joints_[j].type != Type::kWeld) return false;
  }
  return true;
}

void ReferenceTree::CenterOfMass(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                 bool moving_only, double* mass, Eigen::Vector3d* c,
                                 Eigen::Vector3d* cdot) const {
  const std::vector<BodyKinematics> k = Kinematics(*this, q, &v);
  *mass = 0.0;
  *c = *cdot = Vec3::Zero();
  for (int i = 0; i < num_bodies(); ++i) {
    if (moving_only && WeldedToWorld(i)) continue;
    const double m = bodies_[i].mass;
    const Vec3 r = k[i].R * bodies_[i].com;  // from the body origin to its centre of mass
    const Vec3 w = k[i].R * k[i].vel.head<3>();
    *mass += m;
    *c += m * (k[i].a + r);
    *cdot += m * (k[i].R * k[i].vel.tail<3>() + w.cross(r));
  }
  *c /= *mass;
  *cdot /= *mass;
}

double ReferenceTree::KineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  const std::vector<BodyKinematics> k = Kinematics(*this, q, &v);
  double T = 0.0;
  for (int i = 0; i < num_bodies(); ++i) {
    T += 0.5 * k[i].vel.dot(SpatialInertia(bodies_[i]) * k[i].vel);
  }
  return T;
}

double ReferenceTree::PotentialEnergy(const Eigen::VectorXd& q) const {
  const std::vector<BodyKinematics> k = Kinematics(*this, q, nullptr);
  double V = 0.0;
  for (int i = 0; i < num_bodies(); ++i) {
    V -= bodies_[i].mass * gravity_.dot(k[i].a + k[i].R * bodies_[i].com);
  }
  return V;
}

Eigen::VectorXd ReferenceTree::ConstrainedAcceleration(const Eigen::VectorXd& q,
                                                       const Eigen::VectorXd& v_full,
                                                       const Eigen::MatrixXd& C,
                                                       const Eigen::VectorXd& tau_full) const {
  if (C.rows() != nv_ || tau_full.size() != nv_) {
    throw std::invalid_argument("ReferenceTree: C or tau_full has the wrong size");
  }
  const Eigen::MatrixXd Mw = C.transpose() * MassMatrix(q) * C;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(Mw);
  return ldlt.solve(C.transpose() * (tau_full - Bias(q, v_full)));
}

}  // namespace orthodyn::testing
