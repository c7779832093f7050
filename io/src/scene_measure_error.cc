// Running a scene to its reference times and measuring a run's error as its reference defines it
// (scene_reference.h). Not in any stepping loop: it may allocate.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/simple_pendulum.h"
#include "orthodyn/core/symmetric_body.h"
#include "orthodyn/core/torque_free_body.h"
#include "orthodyn/io/scene.h"
#include "orthodyn/io/scene_reference.h"
#include "orthodyn/solvers/dopri5.h"
#include "orthodyn/solvers/generalized_alpha.h"
#include "orthodyn/solvers/rattle.h"

namespace orthodyn {
namespace {

void CheckHasReference(const Scene& scene, const char* caller) {
  if (scene.reference.kind == SceneReferenceKind::kNone) {
    throw std::invalid_argument(
        fmt::format("{}: scene '{}' ({}) has no <reference>", caller, scene.name, scene.source));
  }
}

// One state per reference time, each of the model and at its time (to the round-off of t).
void CheckStates(const Scene& scene, const std::vector<State>& states, const char* what) {
  const std::vector<double>& times = scene.reference.times;
  if (states.size() != times.size()) {
    throw std::invalid_argument(
        fmt::format("MeasureError: scene '{}': {} has {} states for {} reference times", scene.name,
                    what, states.size(), times.size()));
  }
  for (size_t i = 0; i < times.size(); ++i) {
    if (states[i].num_bodies() != scene.model.num_bodies() ||
        states[i].xdot.size() != states[i].x.size()) {
      throw std::invalid_argument(
          fmt::format("MeasureError: scene '{}': {} state {} does not fit the model ({} bodies)",
                      scene.name, what, i, scene.model.num_bodies()));
    }
    if (std::abs(states[i].t - times[i]) > 1e-12 * std::max(1.0, times[i])) {
      throw std::invalid_argument(fmt::format(
          "MeasureError: scene '{}': {} state {} is at t = {}, the reference time is {}",
          scene.name, what, i, states[i].t, times[i]));
    }
  }
}

Vec3 PointPosition(const State& s, BodyIndex b, const Vec3& point) {
  return s.R(b) * point + s.a(b);
}

double ExactError(const Scene& scene, const std::vector<State>& states) {
  const SceneReference& ref = scene.reference;
  const BodyIndex b = ref.body;
  const State& start = scene.state;
  const Vec3 J = scene.model.body(b).inertia_G().diagonal();
  double error = 0.0;
  switch (ref.solution) {
    case ExactSolution::kSymmetricTop: {
      const Vec3 omega0 = start.AngularVelocityBody(b);
      for (const State& s : states) {
        const Mat3 exact = SymmetricBodyRotation(J(0), J(2), omega0, start.R(b), s.t);
        error = std::max(error, (s.R(b) - exact).norm());
      }
      break;
    }
    case ExactSolution::kTorqueFreeBody: {
      const TorqueFreeBody exact(J, start.AngularVelocityBody(b));
      const double m0 = J.cwiseProduct(start.AngularVelocityBody(b)).norm();
      for (const State& s : states) {
        const Vec3 m = J.cwiseProduct(s.AngularVelocityBody(b));
        error = std::max(error, (m - exact.BodyAngularMomentum(s.t)).norm() / m0);
      }
      break;
    }
    case ExactSolution::kSimplePendulum: {
      // The plane of the motion: the downward direction and the horizontal part of the start;
      // φ₀ ∈ [0, π) from the downward vertical towards that horizontal.
      const Vec3 down = scene.model.gravity().normalized();
      const Vec3 r0 = PointPosition(start, b, ref.point) - ref.pivot;
      const Vec3 horizontal_part = r0 - r0.dot(down) * down;
      const Vec3 side = horizontal_part.norm() > 0.0 ? horizontal_part.normalized() : Vec3::Zero();
      const double length = r0.norm();
      const SimplePendulum exact(length, scene.model.gravity().norm(),
                                 std::atan2(horizontal_part.norm(), r0.dot(down)));
      for (const State& s : states) {
        const double phi = exact.Angle(s.t);
        const Vec3 p = ref.pivot + length * (std::sin(phi) * side + std::cos(phi) * down);
        error = std::max(error, (PointPosition(s, b, ref.point) - p).norm());
      }
      break;
    }
  }
  return error;
}

double PublishedError(const Scene& scene, const std::vector<State>& states) {
  const SceneReference& ref = scene.reference;
  const JointSpace space(scene.model, JointSpaceOptions{true});
  Eigen::VectorXd q;
  double error = 0.0;
  for (const ReferenceValue& v : ref.values) {
    const auto at = std::lower_bound(ref.times.begin(), ref.times.end(), v.t);
    const State& s = states[static_cast<size_t>(at - ref.times.begin())];
    Eigen::VectorXd computed;
    switch (v.quantity) {
      case ReferenceValue::Quantity::kJointPosition:
        space.GetPositions(s, &q);
        computed = q.segment(space.position_offset(v.joint), v.value.size());
        break;
      case ReferenceValue::Quantity::kPointPosition:
        computed = PointPosition(s, v.body, v.point);
        break;
      case ReferenceValue::Quantity::kAngularVelocity:
        computed = Eigen::VectorXd::Constant(1, s.AngularVelocityWorld(v.body)(v.axis));
        break;
    }
    double e = (computed - v.value).norm();
    if (ref.relative) e /= v.value.norm();
    error = std::max(error, e);
  }
  return error;
}

}  // namespace

std::unique_ptr<Integrator> MakeSceneIntegrator(const Model& model, const SceneIntegrator& settings,
                                                bool track_energy) {
  std::unique_ptr<Integrator> integrator;
  if (settings.name == "generalized-alpha") {
    GeneralizedAlphaOptions options;
    options.rho_infinity = settings.rho_infinity;
    options.track_energy = track_energy;
    integrator = std::make_unique<GeneralizedAlpha>(model, options);
  } else if (settings.name == "rattle") {
    RattleOptions options;
    options.track_energy = track_energy;
    integrator = std::make_unique<Rattle>(model, options);
  } else if (settings.name == "dopri5") {
    Dopri5Options options;
    options.track_energy = track_energy;
    integrator = std::make_unique<Dopri5>(model, options);
  } else {
    return MakeIntegrator(settings.name, model, settings.options);  // throws, naming the known
  }
  integrator->set_options(settings.options);
  return integrator;
}

std::vector<State> RunToReferenceTimes(const Scene& scene, const SceneIntegrator& settings,
                                       IntegratorStats* stats) {
  CheckHasReference(scene, "RunToReferenceTimes");
  const std::unique_ptr<Integrator> integrator =
      MakeSceneIntegrator(scene.model, settings, /*track_energy=*/stats != nullptr);
  State s = scene.state;
  std::vector<State> out;
  for (const double t : scene.reference.times) {
    if (settings.options.rtol > 0.0) {
      integrator->Advance(&s, t, settings.h);
    } else {
      // Equal steps of at most h, each aimed at its point of the grid rather than added to t:
      // Advance's steps of h would leave a sliver of round-off before t (a step of 1e-14 after
      // 125 steps of 0.04), and generalized-α's acceleration history does not survive one.
      const double t0 = s.t;
      const double n = std::max(1.0, std::ceil((t - t0) / settings.h * (1.0 - 1e-12)));
      for (double k = 1.0; k <= n; k += 1.0) {
        integrator->Step(&s, t0 + (t - t0) * (k / n) - s.t);
      }
    }
    out.push_back(s);
  }
  if (stats != nullptr) *stats = integrator->stats();
  return out;
}

double MeasureError(const Scene& scene, const std::vector<State>& states,
                    const std::vector<State>* self_reference) {
  CheckHasReference(scene, "MeasureError");
  CheckStates(scene, states, "the run");
  switch (scene.reference.kind) {
    case SceneReferenceKind::kExact:
      return ExactError(scene, states);
    case SceneReferenceKind::kPublished:
      return PublishedError(scene, states);
    case SceneReferenceKind::kSelf: {
      if (self_reference == nullptr) {
        throw std::invalid_argument(fmt::format(
            "MeasureError: scene '{}' has a self reference: pass its run at the reference times "
            "(RunToReferenceTimes(scene, scene.reference.self))",
            scene.name));
      }
      CheckStates(scene, *self_reference, "the self reference");
      double error = 0.0;
      for (size_t i = 0; i < states.size(); ++i) {
        error = std::max(error, (states[i].x - (*self_reference)[i].x).cwiseAbs().maxCoeff());
      }
      return error;
    }
    case SceneReferenceKind::kNone:
      break;
  }
  return 0.0;  // unreachable: CheckHasReference threw
}

}  // namespace orthodyn
