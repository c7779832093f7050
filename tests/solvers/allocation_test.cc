// The stepping loop allocates nothing (DEVELOPERS standards): every buffer lives in the
// Workspace. This executable replaces the global operator new to count allocations, so it is a
// test binary of its own.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/io/robot.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/dopri5.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/generalized_alpha.h"
#include "orthodyn/solvers/rattle.h"
#include "orthodyn/solvers/workspace.h"
#include "testing/revolute_chain.h"

namespace {
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

// Eigen's heap matrices and CHOLMOD allocate with malloc, not operator new: on glibc the test
// also replaces malloc, calloc and realloc for the whole process (libraries included), forwarding
// to glibc's own. The sanitizers replace malloc themselves, so there only operator new is counted.
#if defined(__SANITIZE_ADDRESS__)
#define ORTHODYN_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ORTHODYN_COUNT_MALLOC 0
#endif
#endif
#if !defined(ORTHODYN_COUNT_MALLOC) && defined(__GLIBC__)
#define ORTHODYN_COUNT_MALLOC 1
#endif
#ifndef ORTHODYN_COUNT_MALLOC
#define ORTHODYN_COUNT_MALLOC 0
#endif

#if ORTHODYN_COUNT_MALLOC
namespace {
std::atomic<long> mallocs{0};
}  // namespace
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* malloc(std::size_t size) {
  ++mallocs;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  ++mallocs;
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  ++mallocs;
  return __libc_realloc(p, size);
}
}
#endif

namespace {
// Heap allocations of any kind so far: operator new, and malloc where it can be counted.
long HeapAllocations() {
  static const bool noted = [] {
    if (!ORTHODYN_COUNT_MALLOC) {
      std::printf(
          "note: malloc is not counted in this build (a sanitizer owns it); operator new is\n");
    }
    return true;
  }();
  (void)noted;
#if ORTHODYN_COUNT_MALLOC
  return allocations.load() + mallocs.load();
#else
  return allocations.load();
#endif
}
}  // namespace

namespace orthodyn {
namespace {

// A chain with every kind of work a step does: joints of several types, gravity, a damper, a
// point spring, an effort.
Model BusyChain() {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  const char* types[] = {"revolute", "universal", "spherical", "prismatic", "revolute"};
  BodyIndex parent = kWorld;
  for (int i = 0; i < 5; ++i) {
    const BodyIndex body = builder.AddBody(
        Body("b" + std::to_string(i), 1.0, Vec3(0, 0, -0.2), Vec3(0.02, 0.03, 0.01).asDiagonal()));
    JointSpec spec;
    spec.name = "j" + std::to_string(i);
    spec.type = types[i];
    spec.bodies = {parent, body};
    spec.axis = Vec3(1, 0.2, 0).normalized();
    if (parent != kWorld) spec.X_PJ.col(3) = Vec3(0, 0, -0.4);
    auto joint = registry.Create(spec);
    const int nq = joint->num_positions();
    const JointIndex j = builder.AddJoint(std::move(joint));
    if (nq == 1) {
      builder.AddForceElement(std::make_unique<JointSpringDamper>("d" + std::to_string(i), j, 0.5,
                                                                  0.1, Eigen::VectorXd::Zero(1)));
    }
    parent = body;
  }
  builder.AddForceElement(std::make_unique<PointSpringDamper>(
      "spring", kWorld, Vec3(0.3, 0, 0), BodyIndex(4), Vec3::Zero(), 10.0, 0.2, 1.0));
  builder.SetGravity(Vec3(0, 0, -9.81));
  return std::move(builder).Build();
}

// Every joint at 0.1, moving at 0.2.
State MovingBusyChain(const Model& model) {
  const JointSpace space(model);
  State s(model);
  space.SetState(Eigen::VectorXd::Constant(space.num_positions(), 0.1),
                 Eigen::VectorXd::Constant(space.num_velocities(), 0.2), &s);
  return s;
}

// Each factorization of the joint rows' Schur complement (CHOLMOD and the in-house simplicial
// and block-tree ones that small scenes and trees take) keeps its workspaces between calls.
class AllocationByFactorization : public ::testing::TestWithParam<SchurFactorization> {};

TEST_P(AllocationByFactorization, RattleStepsAndForwardDynamicsAllocateNothing) {
  const Model model = BusyChain();
  State s = MovingBusyChain(model);
  WorkspaceOptions options;
  options.schur_factorization = GetParam();
  Rattle rattle(model, RattleOptions{}, options);
  Workspace ws(model, options);
  ASSERT_EQ(ws.schur_factorization(), GetParam());
  ASSERT_EQ(rattle.workspace().schur_factorization(), GetParam());
  rattle.Step(&s, 1e-3);  // the first step sizes CHOLMOD's own workspaces
  CalcForwardDynamics(model, s, &ws);
  const long before = HeapAllocations();
  for (int n = 0; n < 200; ++n) rattle.Step(&s, 1e-3);
  for (int n = 0; n < 20; ++n) CalcForwardDynamics(model, s, &ws);
  EXPECT_EQ(HeapAllocations() - before, 0);
  EXPECT_GT(rattle.stats().steps, 200);
}

// A run's first step checks the initial state against the constraints with one factorization.
// It factors in the integrator's own Workspace (without compliant rows, whose rows the check must
// not hold), not in another one set up for it at the cost of the integrator's construction (2 s
// at 10⁵ bodies); the step then reuses that factor.
TEST_P(AllocationByFactorization, RattleFirstStepOnTheConstraintsAllocatesNothing) {
  if (GetParam() == SchurFactorization::kCholmod) {
    GTEST_SKIP() << "CHOLMOD sizes its own workspaces at its first numeric factorization";
  }
  const Model model = testing::RevoluteChain(8);
  State s = testing::DisplacedChain(model);
  WorkspaceOptions options;
  options.schur_factorization = GetParam();
  Rattle rattle(model, RattleOptions{}, options);
  ASSERT_EQ(rattle.workspace().schur_factorization(), GetParam());
  const int factorizations = rattle.workspace().num_numeric_factorizations();
  const long before = HeapAllocations();
  rattle.Step(&s, 1e-3);
  EXPECT_EQ(HeapAllocations() - before, 0);
  EXPECT_EQ(rattle.stats().initial_position_correction, 0.0);  // the check found nothing to do
  // one for the check and the start of the step, one at its end
  EXPECT_EQ(rattle.workspace().num_numeric_factorizations() - factorizations, 2);
}

// Generalized-α's Newton iteration factors at every iterate and keeps its acceleration history in
// buffers sized at construction.
// With the constraint Hessians in Newton's matrix (always, and at a step of 10 ms, where GMRES
// has corrections to make), the Hessians' blocks and GMRES's basis are sized at construction too.
TEST_P(AllocationByFactorization, GeneralizedAlphaStepsAllocateNothing) {
  const Model model = BusyChain();
  for (NewtonHessian hessian : {NewtonHessian::kWhenSlow, NewtonHessian::kAlways}) {
    for (double h : {1e-3, 1e-2}) {
      State s = MovingBusyChain(model);
      WorkspaceOptions options;
      options.schur_factorization = GetParam();
      GeneralizedAlphaOptions method;
      method.track_energy = true;
      method.newton_hessian = hessian;
      GeneralizedAlpha integrator(model, method, options);
      ASSERT_EQ(integrator.workspace().schur_factorization(), GetParam());
      const Eigen::VectorXd effort = Eigen::VectorXd::Constant(model.num_coordinates(), 0.01);
      integrator.Step(&s, h, &effort);  // the first step sizes CHOLMOD's own workspaces
      const long before = HeapAllocations();
      for (int n = 0; n < 200; ++n) integrator.Step(&s, h, &effort);
      EXPECT_EQ(HeapAllocations() - before, 0) << "h = " << h;
      EXPECT_EQ(integrator.stats().steps, 201);
    }
  }
  EXPECT_GT(model.num_compliant_rows(), 0);  // the compliant rows' path is the one exercised
}

// Dormand–Prince keeps its stages, its dense output and its projection's buffers from
// construction: fixed steps, and error-controlled Advance() to many output times (which steps past
// them and interpolates), allocate nothing.
TEST_P(AllocationByFactorization, Dopri5StepsAndDenseOutputAllocateNothing) {
  const Model model = BusyChain();
  State s = MovingBusyChain(model);
  WorkspaceOptions options;
  options.schur_factorization = GetParam();
  Dopri5 integrator(model, Dopri5Options{}, options);
  ASSERT_EQ(integrator.workspace().schur_factorization(), GetParam());
  const Eigen::VectorXd effort = Eigen::VectorXd::Constant(model.num_coordinates(), 0.01);
  integrator.Step(&s, 1e-3, &effort);  // the first step sizes CHOLMOD's own workspaces
  IntegratorOptions policy;
  policy.rtol = policy.atol = 1e-8;
  Dopri5 controlled(model, Dopri5Options{}, options);
  controlled.set_options(policy);
  State c = MovingBusyChain(model);
  controlled.Advance(&c, 1e-3, 1e-3, &effort);
  const long before = HeapAllocations();
  for (int n = 0; n < 200; ++n) integrator.Step(&s, 1e-3, &effort);
  for (int n = 2; n <= 200; ++n) controlled.Advance(&c, 1e-3 * n, 1e-3, &effort);
  EXPECT_EQ(HeapAllocations() - before, 0);
  EXPECT_EQ(integrator.stats().steps, 201);
  EXPECT_LT(controlled.stats().steps, 199);  // fewer than outputs: the interpolation is exercised
  EXPECT_NEAR(c.t, 0.2, 1e-15);
}

INSTANTIATE_TEST_SUITE_P(Schur, AllocationByFactorization,
                         ::testing::Values(SchurFactorization::kCholmod,
                                           SchurFactorization::kSimplicial,
                                           SchurFactorization::kBlockTree));

// Forward dynamics through the joint-space API, output-argument form, at a new (q, v, τ) each
// call.
TEST(Allocation, RobotForwardDynamicsAllocatesNothing) {
  const Robot robot = Robot::FromUrdfFile(ORTHODYN_BUNDLED_ARM);
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(6, -0.5, 0.5);
  const Eigen::VectorXd v = Eigen::VectorXd::Constant(6, 0.2);
  const Eigen::VectorXd tau = Eigen::VectorXd::LinSpaced(6, 2.0, -2.0);
  Eigen::VectorXd qdd;
  robot.ForwardDynamics(q, v, tau, &qdd);
  const long before = HeapAllocations();
  for (int n = 0; n < 50; ++n) {
    q(n % 6) += 1e-3;
    robot.ForwardDynamics(q, v, tau, &qdd);
  }
  EXPECT_EQ(HeapAllocations() - before, 0);
  EXPECT_TRUE(qdd.allFinite());
  EXPECT_EQ(qdd.size(), 6);
}

// The joint-space API's stepping loop, with efforts and the energy balance, on the bundled arm
// (joint dampers, merged tool frames).
TEST(Allocation, RobotStepsAllocateNothing) {
  Robot robot = Robot::FromUrdfFile(ORTHODYN_BUNDLED_ARM);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(6, -0.5, 0.5);
  robot.SetState(q, Eigen::VectorXd::Constant(6, 0.2));
  const Eigen::VectorXd tau = Eigen::VectorXd::LinSpaced(6, 2.0, -2.0);
  robot.Step(1e-3, tau);
  const long before = HeapAllocations();
  for (int n = 0; n < 200; ++n) robot.Step(1e-3, tau);
  for (int n = 0; n < 20; ++n) robot.Step(1e-3);
  EXPECT_EQ(HeapAllocations() - before, 0);
  EXPECT_EQ(robot.stats().steps, 221);
}

// The joint-space queries' output-argument forms, at a new state every time (a Step invalidates
// their caches), on the arm's merged tool frame: after one warm-up call they allocate nothing.
TEST(Allocation, RobotQueriesAllocateNothing) {
  Robot robot = Robot::FromUrdfFile(ORTHODYN_BUNDLED_ARM);
  robot.SetState(Eigen::VectorXd::LinSpaced(6, -0.5, 0.5), Eigen::VectorXd::Constant(6, 0.2));
  const Eigen::VectorXd qdd = Eigen::VectorXd::LinSpaced(6, 1.0, -1.0);
  Eigen::MatrixXd M(6, 6);
  Eigen::VectorXd tau(6);
  Jacobian6 J(6, 6), J_local(6, 6);
  const auto query = [&] {
    robot.MassMatrix(&M);
    robot.InverseDynamics(qdd, &tau);
    robot.LinkJacobian("tcp", VelocityFrame::kWorldAxes, &J);
    robot.LinkJacobian("tcp", VelocityFrame::kBodyAxes, &J_local);
  };
  robot.Step(1e-3);
  query();
  const long before = HeapAllocations();
  for (int n = 0; n < 50; ++n) {
    robot.Step(1e-3);
    query();
  }
  EXPECT_EQ(HeapAllocations() - before, 0);
  EXPECT_GT(M.trace(), 0.0);
  EXPECT_NE(J, J_local);
}

}  // namespace
}  // namespace orthodyn
