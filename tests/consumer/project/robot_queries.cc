// Uses the installed orthodyn as robotics code does: a URDF double pendulum (two hinges about y,
// a tool frame merged into the lower link), its mass matrix against the closed form, inverse
// dynamics as the inverse of forward dynamics, and the tool frame's Jacobian against a central
// difference of its pose.

#include <orthodyn/io/robot.h>
#include <orthodyn/io/urdf_loader.h>
#include <orthodyn/joints/registry.h>

#include <cmath>
#include <cstdio>
#include <exception>

namespace {

const char* kPendulum = R"(<robot name="pendulum">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0.4 0 0"/><mass value="1.5"/>
    <inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="lower"><inertial><origin xyz="0.3 0 0"/><mass value="0.8"/>
    <inertia ixx="0.005" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool"/>
  <joint name="shoulder" type="continuous"><parent link="base"/><child link="upper"/>
    <axis xyz="0 1 0"/></joint>
  <joint name="elbow" type="continuous"><parent link="upper"/><child link="lower"/>
    <origin xyz="1 0 0"/><axis xyz="0 1 0"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="lower"/><child link="tool"/>
    <origin xyz="0.6 0 0"/></joint>
</robot>)";

bool Check(const char* what, double error, double tolerance) {
  std::printf("%-40s %.3e (tolerance %.0e)\n", what, error, tolerance);
  return error <= tolerance;
}

int Run() {
  orthodyn::Robot robot(
      orthodyn::LoadUrdfString(kPendulum, orthodyn::JointRegistry::WithBuiltins()));
  Eigen::VectorXd q(2), v(2), tau(2);
  q << 0.7, -1.1;
  v << 0.4, 1.3;
  tau << 0.5, -0.2;
  robot.SetState(q, v);

  // M for links with centres of mass c1, c2 (axial moments I1, I2) hinged l1 apart.
  const double m1 = 1.5, c1 = 0.4, I1 = 0.02, m2 = 0.8, c2 = 0.3, I2 = 0.01, l1 = 1.0;
  const double cos2 = std::cos(q(1));
  Eigen::Matrix2d M_exact;
  M_exact(0, 0) = I1 + m1 * c1 * c1 + I2 + m2 * (l1 * l1 + c2 * c2 + 2 * l1 * c2 * cos2);
  M_exact(0, 1) = M_exact(1, 0) = I2 + m2 * (c2 * c2 + l1 * c2 * cos2);
  M_exact(1, 1) = I2 + m2 * c2 * c2;
  const Eigen::MatrixXd M = robot.MassMatrix();
  bool ok =
      Check("mass matrix vs closed form (relative)", (M - M_exact).norm() / M_exact.norm(), 1e-12);

  // Inverse dynamics undoes forward dynamics (no dampers in this file).
  const Eigen::VectorXd qdd = robot.ForwardDynamics(q, v, tau);
  const Eigen::VectorXd tau_back = robot.InverseDynamics(qdd);
  ok &=
      Check("inverse of forward dynamics (relative)", (tau_back - tau).norm() / tau.norm(), 1e-10);

  // J v against the central difference of the tool's position and rotation along v; the
  // difference is exact to O(h²) = 1e-10 of the second derivatives, which are of order 1.
  const orthodyn::Jacobian6 J = robot.LinkJacobian("tool", orthodyn::VelocityFrame::kWorldAxes);
  const double h = 1e-5;
  robot.SetState(q + h * v, v);
  const orthodyn::Mat34 X_plus = robot.LinkPose("tool");
  robot.SetState(q - h * v, v);
  const orthodyn::Mat34 X_minus = robot.LinkPose("tool");
  robot.SetState(q, v);
  const orthodyn::Mat34 X = robot.LinkPose("tool");
  const orthodyn::Mat34 Xdot = (X_plus - X_minus) / (2 * h);
  const orthodyn::Mat3 W = Xdot.leftCols<3>() * X.leftCols<3>().transpose();  // j(ω), world
  Eigen::Matrix<double, 6, 1> twist;
  twist << 0.5 * (W(2, 1) - W(1, 2)), 0.5 * (W(0, 2) - W(2, 0)), 0.5 * (W(1, 0) - W(0, 1)),
      Xdot.col(3);
  ok &= Check("tool Jacobian vs central difference", (J * v - twist).norm(), 1e-8);

  if (!ok) {
    std::fprintf(stderr, "FAILED\n");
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
