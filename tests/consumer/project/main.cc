// Uses the installed orthodyn: one body hanging from a spherical joint at its frame origin, at
// rest, under gravity. At rest the angular acceleration about the pivot solves J_A ω̇ = c × m g
// (body axes, R = I), and RᵀR̈ = j(ω̇); the pivot does not move, so ä = 0.

#include <orthodyn/core/model.h>
#include <orthodyn/core/state.h>
#include <orthodyn/joints/spherical.h>
#include <orthodyn/solvers/forward_dynamics.h>
#include <orthodyn/solvers/workspace.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cstdio>
#include <exception>
#include <memory>
#include <utility>

namespace {

using orthodyn::Mat3;
using orthodyn::Mat34;
using orthodyn::Vec3;

int Run() {
  const double m = 2.0;
  const Vec3 c(0.5, 0.0, 0.0);
  const Mat3 J_G = Vec3(0.1, 0.2, 0.3).asDiagonal();
  const Vec3 g(0.0, 0.0, -9.81);

  orthodyn::ModelBuilder builder;
  const orthodyn::BodyIndex body = builder.AddBody(orthodyn::Body("pendulum", m, c, J_G));
  orthodyn::JointSpec spec;
  spec.name = "pivot";
  spec.type = "spherical";
  spec.bodies = {orthodyn::kWorld, body};
  builder.AddJoint(std::make_unique<orthodyn::SphericalJoint>(spec));
  builder.SetGravity(g);
  const orthodyn::Model model = std::move(builder).Build();

  orthodyn::State state(model);
  state.SetBody(body, Mat3::Identity(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  orthodyn::Workspace ws(model);
  orthodyn::CalcForwardDynamics(model, state, &ws);

  if (ws.xddot.size() != 12) {
    std::fprintf(stderr, "xddot has %d entries, expected 12\n", static_cast<int>(ws.xddot.size()));
    return 1;
  }
  const Eigen::Map<const Mat34> Xddot(ws.xddot.data());

  const Mat3 J_A = J_G + m * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
  const Vec3 expected = J_A.ldlt().solve(c.cross(m * g));

  const Mat3 S = state.R(body).transpose() * Xddot.leftCols<3>();  // j(ω̇) at rest
  const Vec3 got(0.5 * (S(2, 1) - S(1, 2)), 0.5 * (S(0, 2) - S(2, 0)), 0.5 * (S(1, 0) - S(0, 1)));
  const double scale = expected.norm();
  const double err_omega = (got - expected).norm() / scale;
  const double err_sym = (S + S.transpose()).norm() / scale;  // RᵀR̈ is skew at rest
  const double err_a = Xddot.col(3).norm() / scale;           // the pivot stays put

  std::printf("omega_dot expected (%.15g, %.15g, %.15g)\n", expected.x(), expected.y(),
              expected.z());
  std::printf("omega_dot got      (%.15g, %.15g, %.15g)\n", got.x(), got.y(), got.z());
  std::printf("relative errors: omega_dot %.3e, sym(R^T Rddot) %.3e, addot %.3e\n", err_omega,
              err_sym, err_a);
  const double tol = 1e-12;
  if (!(err_omega <= tol && err_sym <= tol && err_a <= tol)) {
    std::fprintf(stderr, "FAILED: a relative error exceeds %g\n", tol);
    return 1;
  }
  std::printf("OK\n");
  return 0;
}

}  // namespace

int main() {
  try {
    return Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAILED: %s\n", e.what());
    return 1;
  }
}
