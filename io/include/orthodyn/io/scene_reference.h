#pragma once

/// @file
/// A scene's reference solution (<reference> in the scene file, io/cli/README.md "Scene
/// references"): what a run is compared with, at which times, and how its error is measured, so
/// that a work-precision report (error against CPU time) can score any integrator on any scene.
///
/// Three kinds. `exact`: a closed form (symmetric top, torque-free asymmetric body, simple
/// pendulum) whose parameters come from the scene's bodies and initial state. `published`: numbers
/// from the literature (joint coordinates, a point's position, an angular velocity component).
/// `self`: the same scene run at a much tighter setting, labelled so.
///
/// @code
///   Scene scene = LoadSceneFile("examples/scenes/heavy-top.xml", registry);
///   SceneIntegrator run = scene.integrator;
///   std::vector<State> states = RunToReferenceTimes(scene, run);
///   std::vector<State> self;  // filled only for a `self` reference
///   if (scene.reference.kind == SceneReferenceKind::kSelf) {
///     self = RunToReferenceTimes(scene, scene.reference.self);
///   }
///   const double error = MeasureError(scene, states, self.empty() ? nullptr : &self);
/// @endcode

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "orthodyn/core/state.h"
#include "orthodyn/core/types.h"
#include "orthodyn/export.h"
#include "orthodyn/solvers/integrator.h"

namespace orthodyn {

struct Scene;

/// <integrator name h rtol atol h_min rho_infinity>: which method, its step and its error
/// control. The defaults are the command line's (`orthodyn simulate`).
struct SceneIntegrator {
  std::string name = "rattle";  ///< IntegratorNames(): rattle, generalized-alpha, dopri5
  double h = 1e-3;              ///< the step, or with options.rtol > 0 the first trial step
  IntegratorOptions options;    ///< rtol, atol, h_min
  double rho_infinity = 0.9;    ///< generalized-α's ρ∞ (GeneralizedAlphaOptions)
};

enum class SceneReferenceKind {
  kNone,       ///< the scene has no <reference>
  kExact,      ///< a closed form (ExactSolution)
  kPublished,  ///< published values (ReferenceValue)
  kSelf,       ///< the scene itself at a much tighter setting (SceneReference::self)
};

/// "exact", "published", "self (the scene at a much tighter setting)" or "none", for reports.
ORTHODYN_EXPORT const char* SceneReferenceKindName(SceneReferenceKind kind);

/// The closed forms a scene can name (`solution="..."`), each evaluated from the scene's body and
/// initial state at t = 0, and what its error is:
enum class ExactSolution {
  /// symmetric-top (core/symmetric_body.h): the body's inertia about its centre of mass is
  /// diag(A, A, C); error max_t ‖R(t) − R_exact(t)‖_F.
  kSymmetricTop,
  /// torque-free-body (core/torque_free_body.h): inertia diag(I₁, I₂, I₃), I₁ < I₂ < I₃; error
  /// max_t |m(t) − m_exact(t)| / |m(0)|, m the body-axes angular momentum J ω.
  kTorqueFreeBody,
  /// simple-pendulum (core/simple_pendulum.h): a point of the body (`point`, body frame) at
  /// length L from the fixed `pivot` (world), released at rest, under the model's gravity; error
  /// max_t |p(t) − p_exact(t)| (m).
  kSimplePendulum,
};

/// One published number (or vector) at one time.
struct ReferenceValue {
  enum class Quantity {
    kJointPosition,    ///< <value t joint q>: a tree joint's positions (JointSpace convention)
    kPointPosition,    ///< <value t body point position>: a body point's world position
    kAngularVelocity,  ///< <value t body axis omega>: one world component of a body's ω
  };
  Quantity quantity = Quantity::kJointPosition;
  double t = 0.0;
  JointIndex joint;
  BodyIndex body;
  Vec3 point = Vec3::Zero();  ///< body frame
  int axis = 0;               ///< 0, 1, 2: x, y, z
  Eigen::VectorXd value;      ///< the published number(s)
};

/// A published CPU figure (<cpu integrator seconds error>), for the report's plot.
struct PublishedCpu {
  std::string integrator;
  double seconds = 0.0;
  double error = 0.0;
};

/// The scene's <reference> (Scene::reference).
struct SceneReference {
  SceneReferenceKind kind = SceneReferenceKind::kNone;
  std::string source;   ///< the citation
  std::string measure;  ///< one sentence: how the error is measured (for the report)
  std::vector<PublishedCpu> cpu;
  /// The times MeasureError takes states at: increasing, distinct, > 0 (published: the values'
  /// times; exact and self: the `times` attribute).
  std::vector<double> times;

  /// @name published
  ///@{
  std::vector<ReferenceValue> values;
  /// error="relative": each value's error is |computed − published| / |published|; "absolute"
  /// (the default): |computed − published| (the Euclidean norm for a vector).
  bool relative = false;
  ///@}

  /// @name exact
  ///@{
  ExactSolution solution = ExactSolution::kSymmetricTop;
  BodyIndex body;
  Vec3 point = Vec3::Zero();  ///< simple-pendulum: the bob, body frame
  Vec3 pivot = Vec3::Zero();  ///< simple-pendulum: the fixed point, world
  ///@}

  /// self: the integrator and the much tighter setting of the reference run (<self>, the
  /// attributes of <integrator>).
  SceneIntegrator self;
};

/// The integrator `settings` names for the scene's model, with its options (and ρ∞);
/// `track_energy` switches on its energy tracking (IntegratorStats::max_energy_error), an output
/// that costs one energy evaluation per step.
ORTHODYN_EXPORT std::unique_ptr<Integrator> MakeSceneIntegrator(const Model& model,
                                                                const SceneIntegrator& settings,
                                                                bool track_energy = false);

/// Runs the scene from its initial state with `settings` and returns the state at each of
/// scene.reference.times. With error control (rtol > 0), Integrator::Advance from one time to the
/// next (dopri5 interpolates there); with fixed steps, each interval is cut into equal steps of at
/// most h (so that the reported h is the one run, and no sliver of a step is left before a
/// reference time).
/// With `stats`, the energy is tracked and *stats is the integrator's IntegratorStats at the end
/// of the run (a work-precision report's steps, residuals and energy drift).
/// @throws NumericalError as Advance does; std::invalid_argument for a scene without a reference.
ORTHODYN_EXPORT std::vector<State> RunToReferenceTimes(const Scene& scene,
                                                       const SceneIntegrator& settings,
                                                       IntegratorStats* stats = nullptr);

/// The error of a run as the scene's reference defines it (SceneReference::measure):
/// - exact: the solution's error (ExactSolution) over the times;
/// - published: the largest error of the values (absolute or relative);
/// - self: max over the times and every body coordinate x = vec[R | a] of |x − x_self|.
/// `states[i]` is the run at reference.times[i]; `self_reference` (the reference run at the same
/// times, RunToReferenceTimes(scene, reference.self)) is needed for a self reference only.
/// @throws std::invalid_argument for a scene without a reference, a count of states that is not
///   the count of times, a state at another time (beyond its round-off) or not of the model, or a
///   self reference without `self_reference`.
ORTHODYN_EXPORT double MeasureError(const Scene& scene, const std::vector<State>& states,
                                    const std::vector<State>* self_reference = nullptr);

}  // namespace orthodyn
