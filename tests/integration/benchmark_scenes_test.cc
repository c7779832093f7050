// The benchmark scenes of examples/scenes (issue 11, shared/references/README.md) with their
// <reference>: each loads and starts on its constraints; the acceptance points cheap enough for
// CI (the heavy top, Andrews' angles with three integrators, A01 at t = 2000 with dopri5); the
// orders on the smooth exact scenes; the closed forms against tight integrations; and
// MeasureError on fake runs with a known error. Every run prints its error and CPU time.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "orthodyn/core/invariants.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/simple_pendulum.h"
#include "orthodyn/core/symmetric_body.h"
#include "orthodyn/core/torque_free_body.h"
#include "orthodyn/io/scene.h"
#include "orthodyn/io/scene_reference.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/redundant_rows.h"
#include "orthodyn/solvers/workspace.h"
#include "testing/constraint_residuals.h"
#include "testing/read_text.h"

namespace orthodyn {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// The longest runs are shortened under the address sanitizer, which makes them ten times slower.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kUnderAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kUnderAddressSanitizer = true;
#else
constexpr bool kUnderAddressSanitizer = false;
#endif
#else
constexpr bool kUnderAddressSanitizer = false;
#endif
constexpr double kPi = 3.14159265358979323846;

const char* const kBenchmarks[] = {"symmetric-top.xml",   "torque-free-body.xml", "iftomm-a01.xml",
                                   "andrews.xml",         "heavy-top.xml",        "chain-10.xml",
                                   "cart-pole-light.xml", "iftomm-a02-n40.xml"};

Scene LoadExample(const std::string& name) {
  JointRegistry registry = JointRegistry::WithBuiltins();
  return LoadSceneFile(std::filesystem::path(ORTHODYN_EXAMPLE_SCENES) / name, registry);
}

double ProcessCpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

SceneIntegrator Setting(const std::string& name, double h, double rtol = 0.0, double atol = 1e-8) {
  SceneIntegrator s;
  s.name = name;
  s.h = h;
  s.options.rtol = rtol;
  s.options.atol = atol;
  return s;
}

// Runs the scene with `setting` and returns MeasureError, printing it with the CPU time.
double ErrorOf(const Scene& scene, const SceneIntegrator& setting) {
  std::vector<State> self;
  if (scene.reference.kind == SceneReferenceKind::kSelf) {
    self = RunToReferenceTimes(scene, scene.reference.self);
  }
  const double start = ProcessCpuSeconds();
  const std::vector<State> states = RunToReferenceTimes(scene, setting);
  const double cpu = ProcessCpuSeconds() - start;
  const double error = MeasureError(scene, states, self.empty() ? nullptr : &self);
  std::printf("%s, %s, h %g, rtol %g: error %.3e, cpu %.3f s\n", scene.name.c_str(),
              setting.name.c_str(), setting.h, setting.options.rtol, error, cpu);
  return error;
}

// Every example scene loads on its constraints (but those named off-manifold-*, which are off on
// purpose), and the benchmark scenes have their references.
TEST(BenchmarkScenes, EveryExampleLoadsOnItsConstraintsWithAReference) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(ORTHODYN_EXAMPLE_SCENES)) {
    if (entry.path().extension() != ".xml") continue;
    ++count;
    const Scene scene = LoadExample(entry.path().filename().string());
    testing::ConstraintResidualsAt r;
    if (scene.model.num_joint_rows() > 0) {
      r = testing::ConstraintResiduals(scene.model, scene.state);
    } else {  // a free body: only RᵀR = I and RᵀṘ skew (ConstraintResiduals needs joint rows)
      for (int b = 0; b < scene.model.num_bodies(); ++b) {
        const Mat3 R = scene.state.R(BodyIndex(b));
        const Mat3 W = R.transpose() * scene.state.Xdot(BodyIndex(b)).leftCols<3>();
        r.position = std::max(r.position, OrthonormalityError(R));
        r.velocity = std::max(r.velocity, (W + W.transpose()).cwiseAbs().maxCoeff());
      }
    }
    // The joints place every tree child to round-off, and the loops close to the round-off of the
    // typed coordinates (Andrews' 30 digits): a few ε of each coordinate's scale.
    const double x_scale = std::max(1.0, scene.state.x.cwiseAbs().maxCoeff());
    const double xdot_scale = std::max(1.0, scene.state.xdot.cwiseAbs().maxCoeff());
    if (entry.path().filename().string().rfind("off-manifold", 0) == 0) {
      // off the manifold on purpose, for the projection at the first step
      EXPECT_GT(r.position, 1e-4) << entry.path();
      continue;
    }
    EXPECT_LE(r.position, 16 * kEpsilon * x_scale) << entry.path();
    EXPECT_LE(r.velocity, 16 * kEpsilon * xdot_scale) << entry.path();
    std::printf("%s: |Phi| = %.2g, |G xdot| = %.2g\n", entry.path().filename().c_str(), r.position,
                r.velocity);
  }
  EXPECT_GE(count, static_cast<int>(std::size(kBenchmarks)));
  for (const char* name : kBenchmarks) {
    const Scene scene = LoadExample(name);
    EXPECT_NE(scene.reference.kind, SceneReferenceKind::kNone) << name;
    EXPECT_FALSE(scene.reference.source.empty()) << name;
    EXPECT_FALSE(scene.reference.measure.empty()) << name;
    EXPECT_FALSE(scene.reference.times.empty()) << name;
    if (scene.reference.kind == SceneReferenceKind::kSelf) {
      EXPECT_NE(scene.reference.source.find("Self-reference"), std::string::npos)
          << name << ": a self reference must say so";
    }
  }
}

// Issue 11's acceptance: the heavy top within 1e-8 of Brüls, Cardona and Arnold's ω_y(0.01).
TEST(BenchmarkScenes, HeavyTopMeetsThePublishedAngularVelocity) {
  const Scene scene = LoadExample("heavy-top.xml");
  EXPECT_LE(ErrorOf(scene, Setting("rattle", 1e-5)), 1e-8);
  EXPECT_LE(ErrorOf(scene, Setting("dopri5", 1e-5, 1e-12, 1e-14)), 1e-8);
}

// Issue 11's acceptance: the seven angles at t = 0.03 within 1e-6 relative with two integrators,
// within 1e-9 with dopri5 (one test each, to keep each within CI's time per test).
TEST(BenchmarkScenes, AndrewsMeetsThePublishedAnglesWithRattle) {
  EXPECT_LE(ErrorOf(LoadExample("andrews.xml"), Setting("rattle", 1e-6)), 1e-6);
}

TEST(BenchmarkScenes, AndrewsMeetsThePublishedAnglesWithGeneralizedAlpha) {
  EXPECT_LE(ErrorOf(LoadExample("andrews.xml"), Setting("generalized-alpha", 6.25e-7)), 1e-6);
}

TEST(BenchmarkScenes, AndrewsMeetsThePublishedAnglesWithDopri5) {
  EXPECT_LE(ErrorOf(LoadExample("andrews.xml"), Setting("dopri5", 1e-5, 1e-12, 1e-14)), 1e-9);
}

// Issue 11's acceptance: A01's bob within 1e-3 of the exact point at t = 2000 s (845 periods).
TEST(BenchmarkScenes, IftommA01MeetsTheExactPointAtTwoThousandSeconds) {
  const Scene scene = LoadExample("iftomm-a01.xml");
  EXPECT_LE(ErrorOf(scene, Setting("dopri5", 1e-3, 1e-10, 1e-12)), 1e-3);
}

// Issue 11's acceptance: A02 (N = 40) within 1e-3 of the published B0 at t = 1, 5, 10, 20, with
// the benchmark's all-revolute loops: 121 revolutes, 605 rows on 486 coordinates, of which the 40
// closing revolutes repeat 3 each (120 redundant rows, one degree of freedom). Its horizontal
// passages are singular (the mobility jumps to N + 1): dopri5 at rtol 1e-8 steps over all 20.
TEST(BenchmarkScenes, IftommA02MeetsThePublishedPoints) {
  const Scene scene = LoadExample("iftomm-a02-n40.xml");
  EXPECT_EQ(scene.model.num_joint_rows(), 121 * 5);
  const RedundantRows redundant = FindRedundantRows(scene.model, scene.state);
  EXPECT_EQ(redundant.rows.size(), 120u);
  for (const RedundantRows::Entry& e : redundant.rows) {
    EXPECT_EQ(scene.model.joint(e.joint).name().rfind("close", 0), 0u)
        << "row " << e.row << " of " << scene.model.joint(e.joint).name();
  }
  EXPECT_LE(ErrorOf(scene, Setting("dopri5", 1e-3, 1e-8, 1e-9)), 1e-3);
}

// The top of A02's first crank, B0.
Vec3 A02Top(const State& state) {
  return state.R(BodyIndex(0)) * Vec3(0.0, 1.0, 0.0) + state.a(BodyIndex(0));
}

// The published B0 at t = 1, 5, 10, 20 (iftomm-a02-n40.xml's <reference>, 6 digits).
struct A02Point {
  double t;
  Vec3 B0;
};
const A02Point kA02Published[] = {{1.0, Vec3(-1.15357e-1, -9.93324e-1, 0.0)},
                                  {5.0, Vec3(-5.40191e-1, -8.41543e-1, 0.0)},
                                  {10.0, Vec3(1.80513e-1, 9.83573e-1, 0.0)},
                                  {20.0, Vec3(4.10902e-1, 9.11679e-1, 0.0)}};

std::string ReadExample(const std::string& name) {
  const std::filesystem::path file = std::filesystem::path(ORTHODYN_EXAMPLE_SCENES) / name;
  std::string text = testing::ReadText(file);
  if (text.empty()) throw std::runtime_error("cannot read " + file.string());
  return text;
}

// Issue 12: whether a model runs does not depend on its solver path. With thin rods (no axial
// inertia: the augmented path) and with the axial inertia 1e-4 (the Schur path) A02 moves alike,
// since the axial inertia does no work in plane motion: both find the same 120 redundant rows,
// ẍ(0) agrees to round-off, and over the 20 s and all its horizontal passages (dopri5 at the
// scene's rtol 1e-8) B0 agrees at the published points to 1e-9, or where the mechanism itself
// magnifies round-off beyond that (between passages a perturbation grows about 25× per second,
// and each passage multiplies it by about 500), to within the spread that one rounding causes:
// the thin-rod run again from its initial velocity scaled by 1 + 1e-15 (a few units in the last
// place) measures it, and the two paths may differ by at most 4× that.
TEST(BenchmarkScenes, IftommA02MovesAlikeOnBothSolverPaths) {
  const std::string text = ReadExample("iftomm-a02-n40.xml");
  std::string thin = text;
  for (size_t at = thin.find("iyy=\"1e-4\""); at != std::string::npos;
       at = thin.find("iyy=\"1e-4\"", at)) {
    thin.replace(at, 10, "iyy=\"0\"");
  }
  ASSERT_NE(thin, text);
  JointRegistry registry = JointRegistry::WithBuiltins();
  const Scene axial = LoadSceneString(text, registry, "a02-axial.xml");
  const Scene rods = LoadSceneString(thin, registry, "a02-thin.xml");
  Workspace ws_axial(axial.model), ws_rods(rods.model);
  CalcForwardDynamics(axial.model, axial.state, &ws_axial);
  CalcForwardDynamics(rods.model, rods.state, &ws_rods);
  EXPECT_EQ(ws_axial.solver_method().rfind("Schur", 0), 0u) << ws_axial.solver_method();
  EXPECT_EQ(ws_rods.solver_method().rfind("augmented", 0), 0u) << ws_rods.solver_method();
  EXPECT_EQ(ws_axial.redundant_rows().rows.size(), 120u);
  EXPECT_EQ(ws_rods.redundant_rows().rows.size(), 120u);
  EXPECT_LE((ws_axial.xddot - ws_rods.xddot).lpNorm<Eigen::Infinity>(),
            1e-12 * ws_axial.xddot.lpNorm<Eigen::Infinity>());

  const SceneIntegrator setting = Setting("dopri5", 1e-3, 1e-8, 1e-9);
  State a = axial.state, b = rods.state, c = rods.state;
  c.xdot *= 1.0 + 1e-15;  // G ẋ = 0 still holds: a uniform scale of a consistent velocity
  const std::unique_ptr<Integrator> on_axial = MakeSceneIntegrator(axial.model, setting);
  const std::unique_ptr<Integrator> on_rods = MakeSceneIntegrator(rods.model, setting);
  const std::unique_ptr<Integrator> on_rods_again = MakeSceneIntegrator(rods.model, setting);
  const double cpu0 = ProcessCpuSeconds();
  const double t_end = kUnderAddressSanitizer ? 5.0 : 20.0;
  if (kUnderAddressSanitizer) {
    std::printf("note: to t = 5 only, not 20: this build has the address sanitizer\n");
  }
  for (const A02Point& point : kA02Published) {
    if (point.t > t_end) break;
    on_axial->Advance(&a, point.t, setting.h);
    on_rods->Advance(&b, point.t, setting.h);
    on_rods_again->Advance(&c, point.t, setting.h);
    const double paths = (A02Top(a) - A02Top(b)).norm();
    const double rounding = (A02Top(c) - A02Top(b)).norm();
    std::printf("t = %4.1f: B0 on the two paths %.2e apart; one rounding on one path: %.2e\n",
                point.t, paths, rounding);
    EXPECT_LE(paths, std::max(1e-9, 4.0 * rounding)) << "t = " << point.t;
    EXPECT_LE((A02Top(a) - point.B0).norm(), 1e-3) << "t = " << point.t;
    EXPECT_LE((A02Top(b) - point.B0).norm(), 1e-3) << "t = " << point.t;
    EXPECT_LE(testing::ConstraintResiduals(rods.model, b).position, 1e-9) << "t = " << point.t;
    EXPECT_LE(testing::ConstraintResiduals(axial.model, a).position, 1e-9) << "t = " << point.t;
  }
  std::printf("(%.1f s CPU for the three runs)\n", ProcessCpuSeconds() - cpu0);
}

// At rtol 1e-10 the stages come close to A02's passages, where the 40 loops lose rank at once:
// there the Schur solve is ill-conditioned (Ŝ singular at t = 0.72158, or the first refinement
// correction above 1e-10 of the solution) and the passage solver takes the configuration
// (tangent_kkt_solver.h). Without that handover the exact Schur solves amplified the stages'
// distance from the manifold and B0 ended 2e-3 off at t = 20; with it B0 stays on the published
// points to their 6 digits (1e-5 asked) through all passages.
TEST(BenchmarkScenes, IftommA02MeetsThePublishedPointsOnTheSchurPathAtATightTolerance) {
  const Scene scene = LoadExample("iftomm-a02-n40.xml");
  Workspace ws(scene.model);
  CalcForwardDynamics(scene.model, scene.state, &ws);
  ASSERT_EQ(ws.solver_method().rfind("Schur", 0), 0u) << ws.solver_method();
  const SceneIntegrator setting = Setting("dopri5", 1e-3, 1e-10, 1e-11);
  const std::unique_ptr<Integrator> dopri5 = MakeSceneIntegrator(scene.model, setting);
  State state = scene.state;
  const double cpu0 = ProcessCpuSeconds();
  const double t_end = kUnderAddressSanitizer ? 1.0 : 20.0;
  if (kUnderAddressSanitizer) {
    std::printf("note: to t = 1 only, not 20: this build has the address sanitizer\n");
  }
  for (const A02Point& point : kA02Published) {
    if (point.t > t_end) break;
    dopri5->Advance(&state, point.t, setting.h);
    const double error = (A02Top(state) - point.B0).norm();
    std::printf(
        "A02 on the Schur path, dopri5 rtol 1e-10: B0 at t = %4.1f off the published point "
        "by %.3g (%.2f s CPU, %lld steps rejected)\n",
        point.t, error, ProcessCpuSeconds() - cpu0,
        static_cast<long long>(dopri5->stats().rejected_steps));
    EXPECT_LE(error, 1e-5) << "t = " << point.t;  // the published point has 6 digits
    EXPECT_LE(testing::ConstraintResiduals(scene.model, state).position, 1e-9);
  }
}

// Redundant rows are found again when the rank changes: A02 set up at its horizontal passage (every
// rod on the x axis) has 160 dependent rows there, 40 of them dependent only at that instant. Once
// the mechanism has left the passage the Schur path sees fewer small pivots than rows treated,
// finds the rows again (120, as anywhere else), and the run keeps its velocities on the
// constraints to round-off, where treating the 40 as redundant for good left 1.8e-9 over 0.5 s.
TEST(BenchmarkScenes, IftommA02SetUpAtAPassageFindsItsRedundantRowsAgainWhenItLeaves) {
  std::string text = ReadExample("iftomm-a02-n40.xml");
  for (const char* joint : {"crank", "coupler"}) {
    for (int i = 0; i <= 40; ++i) {
      const std::string from =
          "<joint name=\"" + std::string(joint) + std::to_string(i) + "\" q=\"0\"";
      const size_t at = text.find(from);
      if (at == std::string::npos) continue;  // 41 cranks, 40 couplers
      text.replace(at, from.size(),
                   "<joint name=\"" + std::string(joint) + std::to_string(i) + "\" q=\"" +
                       (joint[1] == 'r' ? "-1.5707963267948966" : "1.5707963267948966") + "\"");
    }
  }
  JointRegistry registry = JointRegistry::WithBuiltins();
  const Scene scene = LoadSceneString(text, registry, "a02-horizontal.xml");
  Workspace ws(scene.model);
  CalcForwardDynamics(scene.model, scene.state, &ws);
  ASSERT_EQ(ws.solver_method().rfind("Schur", 0), 0u) << ws.solver_method();
  EXPECT_EQ(ws.redundant_rows().rows.size(), 160u);
  EXPECT_EQ(ws.num_redundancy_detections(), 1);

  const SceneIntegrator setting = Setting("dopri5", 1e-3, 1e-8, 1e-9);
  const std::unique_ptr<Integrator> dopri5 = MakeSceneIntegrator(scene.model, setting);
  State state = scene.state;
  dopri5->Advance(&state, 0.5, setting.h);
  CalcForwardDynamics(scene.model, state, &ws);
  EXPECT_EQ(ws.redundant_rows().rows.size(), 120u);
  EXPECT_EQ(ws.num_redundancy_detections(), 2);
  std::printf("A02 from its passage: velocity residual at most %.2e over 0.5 s\n",
              dopri5->stats().max_velocity_residual);
  EXPECT_LE(dopri5->stats().max_velocity_residual, 1e-12);
}

// Singular passages pass under the integrators' error control: RATTLE at fixed steps stops at
// A02's second passage (t = 1.244: simplified Newton stalls there even with its step halvings, an
// open finding of the stability suite), while with step-doubling error control (rtol 1e-6) it
// shrinks its step to about 1e-6 s next to each passage and goes on. To t = 2 here (two
// passages, B0 at t = 1 within 1e-3 of the published point); the whole 20 s, every passage, take
// 26 s of CPU (`orthodyn simulate` of the scene with that integrator) and end with status ok.
TEST(BenchmarkScenes, IftommA02PassesItsPassagesWithRattleUnderErrorControl) {
  const Scene scene = LoadExample("iftomm-a02-n40.xml");
  const SceneIntegrator setting = Setting("rattle", 1e-3, 1e-6, 1e-7);
  const std::unique_ptr<Integrator> rattle = MakeSceneIntegrator(scene.model, setting);
  State state = scene.state;
  const double cpu0 = ProcessCpuSeconds();
  rattle->Advance(&state, 1.0, setting.h);
  const double error = (A02Top(state) - kA02Published[0].B0).norm();
  const double t_end = kUnderAddressSanitizer ? 1.3 : 2.0;
  rattle->Advance(&state, t_end, setting.h);
  std::printf(
      "A02, RATTLE under error control (rtol 1e-6): B0 at t = 1 off the published point by "
      "%.3g; t = %g reached, smallest step %.3g s (%.2f s CPU)\n",
      error, state.t, rattle->stats().min_step, ProcessCpuSeconds() - cpu0);
  EXPECT_LE(error, 1e-3);
  EXPECT_NEAR(state.t, t_end, 1e-12);  // reached, to round-off of t
  EXPECT_LE(testing::ConstraintResiduals(scene.model, state).position, 1e-9);
}

// Issue 12: Bricard's mechanism (IFToMM A04) has one of its 30 joint rows redundant at every
// configuration; it is found at set-up, in the loop-closing joint, and the mechanism moves with
// its one degree of freedom on the manifold: RATTLE at 1 ms over 5 s (one period and more) keeps
// every residual at round-off (<= 1e-9 asked), the energy within its O(h^2) error, and the
// symmetry of the orthogonal linkage (q_j0 = q_j2 from the symmetric start at rest) to 1e-9.
TEST(BenchmarkScenes, BricardMovesOnTheManifoldWithItsRedundantRowNamedOnce) {
  const Scene scene = LoadExample("bricard.xml");
  const RedundantRows redundant = FindRedundantRows(scene.model, scene.state);
  ASSERT_EQ(redundant.rows.size(), 1u);
  EXPECT_EQ(scene.model.joint(redundant.rows[0].joint).name(), "j5");
  EXPECT_EQ(redundant.Describe(scene.model).find("joint 'j5'"),
            redundant.Describe(scene.model).rfind("joint 'j5'"));
  State state = scene.state;
  const std::unique_ptr<Integrator> rattle =
      MakeSceneIntegrator(scene.model, Setting("rattle", 1e-3), /*track_energy=*/true);
  const JointSpace space(scene.model);
  Eigen::VectorXd q;
  double largest_q0 = 0.0, worst_symmetry = 0.0;
  for (int n = 0; n < 5000; ++n) {
    rattle->Step(&state, 1e-3);
    space.GetPositions(state, &q);
    largest_q0 = std::max(largest_q0, std::abs(q(0)));
    worst_symmetry = std::max(worst_symmetry, std::abs(q(0) - q(2)));
  }
  const IntegratorStats& stats = rattle->stats();
  EXPECT_EQ(stats.rejected_steps, 0);
  EXPECT_LE(stats.max_position_residual, 1e-9);
  EXPECT_LE(stats.max_velocity_residual, 1e-9);
  ASSERT_TRUE(stats.energy_defined);
  // |E0| = 29.4 J; RATTLE's energy error is O(h^2) times the motion's scale (measured 3.9e-6 J)
  EXPECT_LE(stats.max_energy_error, 1e-4);
  EXPECT_GT(largest_q0, 2.5) << "the mechanism locked instead of moving";
  EXPECT_LE(worst_symmetry, 1e-9);
}

// log2 of successive error ratios for h, h/2, h/4, ...
void ExpectOrder(const Scene& scene, const std::string& integrator, double h0, int count,
                 double order, double tolerance) {
  std::vector<double> errors;
  for (int i = 0; i < count; ++i)
    errors.push_back(ErrorOf(scene, Setting(integrator, h0 / (1 << i))));
  for (size_t i = 1; i < errors.size(); ++i) {
    EXPECT_NEAR(std::log2(errors[i - 1] / errors[i]), order, tolerance)
        << scene.name << ", " << integrator << ": between h = " << h0 / (1 << (i - 1))
        << " and half";
  }
}

// Errors against the exact references fall at each method's order over two decades of error
// (RATTLE and generalized-α 2 ± 0.15; dopri5 ≥ 4.5, here at fixed steps above its round-off
// floor, about 1e-12).
TEST(BenchmarkScenes, SymmetricTopErrorsFallAtTheMethodsOrder) {
  const Scene scene = LoadExample("symmetric-top.xml");
  ExpectOrder(scene, "rattle", 0.04, 5, 2.0, 0.15);
  ExpectOrder(scene, "generalized-alpha", 0.04, 5, 2.0, 0.15);
  ExpectOrder(scene, "dopri5", 0.04, 4, 5.0, 0.5);
}

TEST(BenchmarkScenes, TorqueFreeBodyErrorsFallAtTheMethodsOrder) {
  const Scene scene = LoadExample("torque-free-body.xml");
  ExpectOrder(scene, "rattle", 0.04, 5, 2.0, 0.15);
  ExpectOrder(scene, "generalized-alpha", 0.04, 5, 2.0, 0.15);
  ExpectOrder(scene, "dopri5", 0.08, 3, 5.0, 0.5);
}

// The closed forms against tight integrations of their scenes: dopri5 at rtol 1e-12 is accurate
// to about 1e-11 over these runs (its self-convergence), so the closed forms, signs included,
// must agree to that.
TEST(BenchmarkScenes, ClosedFormsAgreeWithTightIntegrations) {
  EXPECT_LE(ErrorOf(LoadExample("symmetric-top.xml"), Setting("dopri5", 1e-3, 1e-12, 1e-14)),
            1e-10);
  EXPECT_LE(ErrorOf(LoadExample("torque-free-body.xml"), Setting("dopri5", 1e-3, 1e-12, 1e-14)),
            1e-10);
  // A01 over its first 4 periods (the long run above checks 1e-3 at 2000 s).
  Scene pendulum = LoadExample("iftomm-a01.xml");
  pendulum.reference.times = {0.3, 1.1, 2.5, 9.5};
  EXPECT_LE(ErrorOf(pendulum, Setting("dopri5", 1e-3, 1e-12, 1e-14)), 1e-9);
}

// The self references run and converge: a looser dopri5 run is close to them, at the distance its
// tolerance promises (rtol 1e-8 over 1 s: 1e-6 leaves a factor 10 on the 1e-7 measured).
TEST(BenchmarkScenes, SelfReferencesAreConvergedRuns) {
  for (const char* name : {"chain-10.xml", "cart-pole-light.xml"}) {
    const Scene scene = LoadExample(name);
    EXPECT_EQ(scene.reference.kind, SceneReferenceKind::kSelf);
    EXPECT_LE(ErrorOf(scene, Setting("dopri5", 1e-4, 1e-8, 1e-10)), 1e-6) << name;
  }
}

// MeasureError on fake runs whose error is known.
TEST(MeasureError, GivesTheErrorOfAFakeRun) {
  {  // published, absolute: the heavy top's ω_y off by 1e-3
    const Scene scene = LoadExample("heavy-top.xml");
    State s = scene.state;
    s.t = 0.01;
    s.SetBody(BodyIndex(0), Mat3::Identity(), Vec3::Zero(),
              Vec3(0.3, 149.8473939540758 + 1e-3, 0.0), Vec3::Zero());
    EXPECT_NEAR(MeasureError(scene, {s}), 1e-3, 150 * kEpsilon);
  }
  {  // published, relative: Andrews' Θ off by 3e-6 relative, the others by less
    const Scene scene = LoadExample("andrews.xml");
    const JointSpace space(scene.model);
    Eigen::VectorXd q(7);
    q << 15.81077119629904 * (1 + 1e-7), -15.75637105984298 * (1 - 3e-6), 0.04082224013073101,
        -0.5347301163226948 * (1 + 2e-6), 0.5244099658805304, 0.5347301163226948, 1.048080741042263;
    // JointSpace order is the model's tree-joint order: beta, Theta, gamma, delta, Phi, epsilon,
    // Omega; the values above are in the test set's order.
    Eigen::VectorXd q_model(7);
    q_model << q(0), q(1), q(2), q(4), q(3), q(6), q(5);
    State s = scene.state;
    s.t = 0.03;
    // SetState also sets the reference positions, so β and Θ read back 2.5 turns out.
    space.SetState(q_model, Eigen::VectorXd::Zero(7), &s);
    EXPECT_NEAR(MeasureError(scene, {s}), 3e-6, 1e-13);
  }
  {  // exact, simple pendulum: the bob 1e-3 off the exact point along z
    const Scene scene = LoadExample("iftomm-a01.xml");
    const SimplePendulum exact(1.0, 9.81, -kPi / 2);
    const double phi = exact.Angle(2000.0);
    State s = scene.state;
    s.t = 2000.0;
    s.SetBody(BodyIndex(0), Mat3::Identity(), Vec3(std::sin(phi), -std::cos(phi), 1e-3),
              Vec3::Zero(), Vec3::Zero());
    EXPECT_NEAR(MeasureError(scene, {s}), 1e-3, 1e-12);
  }
  {  // exact, symmetric top: R off the closed form by a rotation of 1e-4 about x
    const Scene scene = LoadExample("symmetric-top.xml");
    const Mat3 exact =
        SymmetricBodyRotation(2.0, 3.5, Vec3(0.3, -1.1, 2.0), Mat3::Identity(), 10.0);
    const double theta = 1e-4;
    State s = scene.state;
    s.t = 10.0;
    s.SetBody(BodyIndex(0), exact * ExpSkew(Vec3(theta, 0, 0)), Vec3::Zero(), Vec3::Zero(),
              Vec3::Zero());
    // ‖R (E − I)‖_F = ‖E − I‖_F = 2 √2 sin(θ/2) for a rotation E by θ.
    EXPECT_NEAR(MeasureError(scene, {s}), 2 * std::sqrt(2.0) * std::sin(theta / 2), 1e-15);
  }
  {  // exact, torque-free body: m off by 1e-4 |m0| along x at each time, by 2e-4 at t = 15
    const Scene scene = LoadExample("torque-free-body.xml");
    const Vec3 I(1, 2, 3), omega0(0.02, 1, 0.02);
    const TorqueFreeBody exact(I, omega0);
    const double m0 = I.cwiseProduct(omega0).norm();
    std::vector<State> states;
    for (const double t : scene.reference.times) {
      const Vec3 m = exact.BodyAngularMomentum(t) + Vec3((t == 15.0 ? 2e-4 : 1e-4) * m0, 0, 0);
      State s = scene.state;
      s.t = t;
      s.SetBody(BodyIndex(0), Mat3::Identity(), Vec3::Zero(), m.cwiseQuotient(I), Vec3::Zero(),
                VelocityFrame::kBodyAxes);
      states.push_back(s);
    }
    EXPECT_NEAR(MeasureError(scene, states), 2e-4, 1e-14);
  }
  {  // self: one coordinate off by 2e-4 at the second time
    const Scene scene = LoadExample("chain-10.xml");
    std::vector<State> reference(2, scene.state);
    reference[0].t = 0.5;
    reference[1].t = 1.0;
    std::vector<State> run = reference;
    run[1].x(12 * 7 + 9) += 2e-4;
    EXPECT_NEAR(MeasureError(scene, run, &reference), 2e-4, kEpsilon);  // the sum's round-off
    EXPECT_THROW(MeasureError(scene, run), std::invalid_argument);      // no self reference given
    EXPECT_THROW(MeasureError(scene, {run[0]}, &reference), std::invalid_argument);  // 1 of 2
    run[0].t = 0.4;
    EXPECT_THROW(MeasureError(scene, run, &reference), std::invalid_argument);  // wrong time
  }
}

// RATTLE is symplectic: over 1e6 steps of the 10-link pendulum (chain-10, a chaotic swing) its
// energy error oscillates about the modified energy without a trend, so its root mean square over
// the last tenth of the run is within 2x of that over the first tenth (a drift proportional to t
// would make it about 19x). The largest error of a tenth is printed, not asserted: it is an
// extreme value of a chaotic run, one whip of the chain, and measured between 0.014 and 0.031 J
// from tenth to tenth, so a change in rounding alone moves the last-to-first ratio of maxima
// between 0.7 and 2.1, where the RMS stays at 5.5e-4 to 6.3e-4 J. The step is 0.5 ms: at 1 ms the
// chain's fastest whips leave the regime of backward error analysis, and the mean energy error
// wanders by about 0.1 J over 1000 s, its sign set by rounding (README, "Stiff and extreme cases").
// About 30 s in a release build; the address sanitizer makes it ten times that, so there it runs
// 1e5 steps (the same comparison over a tenth of the span).
TEST(BenchmarkScenes, RattleEnergyErrorStaysBoundedOverAMillionStepsOfATenLinkPendulum) {
  constexpr std::int64_t kSteps = kUnderAddressSanitizer ? 100000 : 1000000;
  constexpr std::int64_t kTenth = kSteps / 10;
  constexpr double kStep = 5e-4;
  if (kUnderAddressSanitizer) {
    std::printf("note: 1e5 steps, not 1e6: this build has the address sanitizer\n");
  }
  const Scene scene = LoadExample("chain-10.xml");
  const std::unique_ptr<Integrator> rattle =
      MakeSceneIntegrator(scene.model, Setting("rattle", kStep));
  State state = scene.state;
  const double e0 = *TotalEnergy(scene.model, state);
  double first_max = 0.0, last_max = 0.0, first_squares = 0.0, last_squares = 0.0;
  const double cpu0 = ProcessCpuSeconds();
  for (std::int64_t n = 1; n <= kSteps; ++n) {
    rattle->Step(&state, kStep);
    const double error = std::abs(*TotalEnergy(scene.model, state) - e0);
    if (n <= kTenth) {
      first_max = std::max(first_max, error);
      first_squares += error * error;
    }
    if (n > kSteps - kTenth) {
      last_max = std::max(last_max, error);
      last_squares += error * error;
    }
  }
  const double first_rms = std::sqrt(first_squares / kTenth);
  const double last_rms = std::sqrt(last_squares / kTenth);
  std::printf(
      "RATTLE h = %g, %lld steps: |E - E0| RMS %.3g J in the first tenth, %.3g J in the last "
      "(largest %.3g and %.3g J; %.1f s CPU)\n",
      kStep, static_cast<long long>(kSteps), first_rms, last_rms, first_max, last_max,
      ProcessCpuSeconds() - cpu0);
  ASSERT_TRUE(state.x.allFinite());
  EXPECT_GT(first_rms, 0.0);
  EXPECT_LE(last_rms, 2.0 * first_rms);
}

}  // namespace
}  // namespace orthodyn
