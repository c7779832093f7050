// The paper's example: a symmetric top on a fixed point at its centre of mass, integrated with
// RATTLE and compared with the closed form (DESIGN §1, with the misprint corrected).
//
// Prints CSV: one row per step size, the error of R at t_end against the closed form, the largest
// orthonormality residual and the largest relative energy error over the run.

#include <fmt/format.h>

#include <cmath>
#include <ctime>
#include <memory>

#include "orthodyn/core/invariants.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/spherical.h"
#include "orthodyn/solvers/rattle.h"

namespace {

using orthodyn::Mat3;
using orthodyn::Vec3;

constexpr double kB = 2.0;           // equatorial moment
constexpr double kC = 3.5;           // axial moment
constexpr double kEnd = 10.0;        // s
const Vec3 kOmega0(0.3, -1.1, 2.0);  // body frame

// R(t) = exp[t (j(ω0) + k j(z0))] exp[−t k j(z0)], k = (C/B − 1) ⟨z0, ω0⟩, R(0) = I.
Mat3 ExactRotation(double t) {
  const Vec3 z0 = Vec3::UnitZ();
  const double k = (kC / kB - 1.0) * z0.dot(kOmega0);
  return orthodyn::ExpSkew(t * (kOmega0 + k * z0)) * orthodyn::ExpSkew(-t * k * z0);
}

orthodyn::Model MakeTop() {
  orthodyn::ModelBuilder builder;
  const orthodyn::BodyIndex top =
      builder.AddBody(orthodyn::Body("top", 1.0, Vec3::Zero(), Vec3(kB, kB, kC).asDiagonal()));
  orthodyn::JointSpec pivot;
  pivot.name = "pivot";
  pivot.type = "spherical";
  pivot.bodies = {orthodyn::kWorld, top};
  builder.AddJoint(std::make_unique<orthodyn::SphericalJoint>(pivot));
  return std::move(builder).Build();
}

}  // namespace

int main() {
  const orthodyn::Model model = MakeTop();
  const orthodyn::BodyIndex top(0);
  fmt::print("integrator,h,steps,cpu_s,error_R,orth_residual,energy_rel_error\n");
  for (const double h : {0.1, 0.05, 0.025, 0.0125, 0.00625}) {
    orthodyn::State state(model);
    state.SetBody(top, Mat3::Identity(), Vec3::Zero(), kOmega0, Vec3::Zero(),
                  orthodyn::VelocityFrame::kBodyAxes);
    const double E0 = orthodyn::KineticEnergy(model, state);
    orthodyn::Rattle rattle(model);
    const long steps = std::lround(kEnd / h);
    double orth = 0.0;
    double energy = 0.0;
    const std::clock_t start = std::clock();
    for (long n = 0; n < steps; ++n) {
      rattle.Step(&state, h);
      orth = std::max(orth, orthodyn::OrthonormalityError(state.R(top)));
      energy = std::max(energy, std::abs(orthodyn::KineticEnergy(model, state) - E0) / E0);
    }
    const double cpu = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
    const double error = (state.R(top) - ExactRotation(state.t)).norm();
    fmt::print("rattle,{},{},{:.6f},{:.6e},{:.3e},{:.3e}\n", h, steps, cpu, error, orth, energy);
  }
  return 0;
}
