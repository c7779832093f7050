// A nut on a vertical lead screw, falling and spinning under gravity, with the screw joint loaded
// from the acme.screw plugin at run time.
//
//   orthodyn-screw-demo [path/to/libacme_screw.so]
//
// The nut (a 0.5 kg steel ring, outer radius 40 mm, bore 10 mm, height 13.5 mm) sits on an M20
// coarse thread (pitch 2.5 mm per turn) along the world z axis, starting at rest. Without friction
// the thread back-drives: with lead k = pitch / 2π the nut falls with the constant acceleration
// z̈ = −m g k² / (m k² + I_z) while θ = z / k. Over 3 s it turns by about −20.7 rad (3.3 turns:
// the joint angle is continuous over turns, read nearest the last step's value that RATTLE keeps in
// State::reference_positions) and falls by about 8.2 mm, one pitch per turn.
//
// Prints CSV: t, θ (the joint coordinate), the axial position z of the nut, the closed-form z, and
// the largest constraint residual so far (RATTLE's max |Φ| over joint and orthonormality rows).

#include <fmt/format.h>

#include <cmath>
#include <exception>
#include <string>

#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/joint_inputs.h"
#include "orthodyn/solvers/rattle.h"

#ifndef ORTHODYN_SCREW_PLUGIN_PATH
#define ORTHODYN_SCREW_PLUGIN_PATH "libacme_screw.so"
#endif

namespace {

using orthodyn::Vec3;

constexpr double kMass = 0.5;          // kg
constexpr double kOuterRadius = 0.04;  // m
constexpr double kBoreRadius = 0.01;   // m
constexpr double kHeight = 0.0135;     // m
constexpr double kPitch = 0.0025;      // m per turn (M20 coarse)
constexpr double kGravity = 9.81;      // m/s²
constexpr double kStep = 1e-3;         // s
constexpr int kSteps = 3000;           // 3 s
constexpr int kPrintEvery = 30;
constexpr double kTwoPi = 6.283185307179586476925286766559;

}  // namespace

int main(int argc, char** argv) {
  const std::string plugin = argc > 1 ? argv[1] : ORTHODYN_SCREW_PLUGIN_PATH;
  try {
    orthodyn::JointRegistry registry;
    registry.LoadPlugin(plugin);

    // A thick ring about its own axis z: I_z = m (R² + r²) / 2, I_x = I_y = m (3 (R² + r²) + h²)
    // / 12.
    const double r2 = kOuterRadius * kOuterRadius + kBoreRadius * kBoreRadius;
    const double I_z = 0.5 * kMass * r2;
    const double I_x = kMass * (3.0 * r2 + kHeight * kHeight) / 12.0;
    orthodyn::ModelBuilder builder;
    const orthodyn::BodyIndex nut = builder.AddBody(
        orthodyn::Body("nut", kMass, Vec3::Zero(), Vec3(I_x, I_x, I_z).asDiagonal()));
    orthodyn::JointSpec spec;
    spec.name = "thread";
    spec.type = "acme.screw";
    spec.bodies = {orthodyn::kWorld,
                   nut};  // J = the world frame on the screw, the body frame on the nut
    spec.attributes["pitch"] = fmt::format("{}", kPitch);
    spec.source = "screw_demo";
    builder.AddJoint(registry.Create(spec));
    builder.SetGravity(Vec3(0.0, 0.0, -kGravity));
    const orthodyn::Model model = std::move(builder).Build();
    const orthodyn::Joint& thread = model.joint(orthodyn::JointIndex(0));

    orthodyn::State state(model);  // at X = [I | 0], at rest: θ = 0, z = 0
    orthodyn::Rattle rattle(model);
    orthodyn::JointInputs inputs(model);
    Eigen::VectorXd theta(1);

    const double k = kPitch / kTwoPi;
    const double zddot = -kMass * kGravity * k * k / (kMass * k * k + I_z);
    fmt::print("t,theta,z,z_closed_form,max_residual\n");
    for (int n = 0; n <= kSteps; ++n) {
      if (n > 0) rattle.Step(&state, kStep);
      if (n % kPrintEvery != 0) continue;
      inputs.Bind(state.x, nullptr, state.t, &state.reference_positions);  // θ over turns
      thread.CalcPositions(inputs.input(0), theta);
      fmt::print("{:.3f},{:.12f},{:.12e},{:.12e},{:.3e}\n", state.t, theta[0], state.a(nut).z(),
                 0.5 * zddot * state.t * state.t + 0.0,  // + 0.0: no "-0"
                 rattle.stats().max_position_residual);
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "orthodyn-screw-demo: {}\n", e.what());
    return 1;
  }
  return 0;
}
