#pragma once

// Specs, placements and hand-made references shared by the joint tests.

#include <orthodyn/testing/joint_conformance.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>

#include "orthodyn/core/joint.h"
#include "orthodyn/core/math.h"
#include "orthodyn/joints/framed_joint.h"

namespace orthodyn::testing {

/// A spec with general joint frames (rotated, offset) and an axis that is neither unit length nor
/// aligned with J's axes, so that no term of the rows vanishes by accident.
inline JointSpec GeneralSpec(const std::string& type, const std::string& name = "j") {
  JointSpec spec;
  spec.name = name;
  spec.type = type;
  spec.bodies = {kWorld, BodyIndex(0)};
  spec.X_PJ.leftCols<3>() = RotationFromRpy(Vec3(0.3, -0.2, 0.5));
  spec.X_PJ.col(3) = Vec3(0.2, -0.1, 0.4);
  spec.X_CJ.leftCols<3>() = RotationFromRpy(Vec3(-0.4, 0.1, 0.7));
  spec.X_CJ.col(3) = Vec3(-0.3, 0.25, 0.1);
  spec.axis = Vec3(0.6, -1.0, 1.6);
  return spec;
}

/// v = J_r(q) q̇ for R = exp(j(q)): the body-axes (Jc) angular velocity, RᵀṘ = j(J_r(q) q̇), with
/// J_r(q) = I − (1 − cos θ)/θ² j(q) + (θ − sin θ)/θ³ j(q)², θ = |q|.
inline Eigen::VectorXd SphericalVelocityFromRate(const Eigen::VectorXd& q,
                                                 const Eigen::VectorXd& qdot) {
  const Vec3 phi = q.head<3>();
  const double theta = phi.norm();
  const Mat3 W = Skew(phi);
  double a, b;
  if (theta < 1e-4) {
    a = 0.5 - theta * theta / 24.0;
    b = 1.0 / 6.0 - theta * theta / 120.0;
  } else {
    a = (1.0 - std::cos(theta)) / (theta * theta);
    b = (theta - std::sin(theta)) / (theta * theta * theta);
  }
  const Mat3 Jr = Mat3::Identity() - a * W + b * W * W;
  return Jr * qdot.head<3>();
}

/// The parent's joint frame Jp in the world and its motion.
struct ParentFrame {
  Mat3 R_Jp, Rdot_Jp;
  Vec3 o_Jp, odot_Jp;
};
inline ParentFrame CalcParentFrame(const Joint& joint, const Mat34& X_P, const Mat34& Xdot_P) {
  const Mat3 R_PJ = joint.spec().X_PJ.leftCols<3>();
  const Vec3 p_PJ = joint.spec().X_PJ.col(3);
  return {X_P.leftCols<3>() * R_PJ, Xdot_P.leftCols<3>() * R_PJ,
          X_P.leftCols<3>() * p_PJ + X_P.col(3), Xdot_P.leftCols<3>() * p_PJ + Xdot_P.col(3)};
}

/// A child with a random rotation and angular velocity whose J origin is at o_Jc and moves with
/// ȯ_Jc.
inline void PlaceChildAt(const Joint& joint, std::mt19937& rng, const Vec3& o_Jc,
                         const Vec3& odot_Jc, Mat34* X_C, Mat34* Xdot_C) {
  namespace ci = conformance_internal;
  const Vec3 p_CJ = joint.spec().X_CJ.col(3);
  const Mat3 R_C = ci::RandomRotation(rng);
  const Mat3 Rdot_C = Skew(ci::RandomVec3(rng, 1.5)) * R_C;
  X_C->leftCols<3>() = R_C;
  X_C->col(3) = o_Jc - R_C * p_CJ;
  Xdot_C->leftCols<3>() = Rdot_C;
  Xdot_C->col(3) = odot_Jc - Rdot_C * p_CJ;
}

/// distance: o_Jc = o_Jp + L n (n random unit), turning with a random ω: ȯ_Jc = ȯ_Jp + L ω × n.
inline ChildPlacer DistancePlacer(double length) {
  return [length](const Joint& joint, std::mt19937& rng, const Mat34& X_P, const Mat34& Xdot_P,
                  Mat34* X_C, Mat34* Xdot_C) {
    namespace ci = conformance_internal;
    const ParentFrame f = CalcParentFrame(joint, X_P, Xdot_P);
    const Vec3 n = ci::RandomRotation(rng) * Vec3::UnitX();
    const Vec3 w = ci::RandomVec3(rng, 1.5);
    PlaceChildAt(joint, rng, f.o_Jp + length * n, f.odot_Jp + length * w.cross(n), X_C, Xdot_C);
  };
}

/// o_Jc = o_Jp + R_Jp d with d ∈ span(directions of J) drawn at random, and ḋ in the same span:
/// ȯ_Jc = ȯ_Jp + Ṙ_Jp d + R_Jp ḋ. One direction u: point on line; two directions ⊥ u: point in
/// plane.
inline ChildPlacer OffsetPlacer(std::vector<Vec3> directions_J) {
  return [directions_J](const Joint& joint, std::mt19937& rng, const Mat34& X_P,
                        const Mat34& Xdot_P, Mat34* X_C, Mat34* Xdot_C) {
    namespace ci = conformance_internal;
    const ParentFrame f = CalcParentFrame(joint, X_P, Xdot_P);
    Vec3 d = Vec3::Zero(), ddot = Vec3::Zero();
    for (const Vec3& e : directions_J) {
      d += ci::RandomUniform(rng, 1, 1.5)(0) * e;
      ddot += ci::RandomUniform(rng, 1, 1.5)(0) * e;
    }
    PlaceChildAt(joint, rng, f.o_Jp + f.R_Jp * d, f.odot_Jp + f.Rdot_Jp * d + f.R_Jp * ddot, X_C,
                 Xdot_C);
  };
}

}  // namespace orthodyn::testing
