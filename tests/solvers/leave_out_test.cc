// The engine leaves out what a scene does not need (DESIGN §6): each point is observable as work
// an element is asked to do, counted here.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "orthodyn/core/compliant_rows.h"
#include "orthodyn/core/force_element.h"
#include "orthodyn/core/joint.h"
#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/rattle.h"
#include "orthodyn/solvers/workspace.h"

namespace orthodyn {
namespace {

// A constant push on one body that counts how often it is evaluated; velocity-dependent or not
// as told (a damper would be; a spring or gravity would not).
class CountingPush final : public ForceElement {
 public:
  CountingPush(bool depends_on_velocity, int* evaluations, int* energies)
      : ForceElement("push"),
        depends_on_velocity_(depends_on_velocity),
        evaluations_(evaluations),
        energies_(energies) {}
  void AddGeneralizedForce(const Model&, const State&,
                           Eigen::Ref<Eigen::VectorXd> f) const override {
    ++*evaluations_;
    f(9) += 0.3;  // a force along x on body 0 (column 3 of its 3×4 block)
  }
  bool depends_on_velocity() const override { return depends_on_velocity_; }
  bool is_conservative() const override { return !depends_on_velocity_; }
  double PotentialEnergy(const Model&, const State& s) const override {
    ++*energies_;
    return -0.3 * s.x(9);
  }

 private:
  bool depends_on_velocity_;
  int* evaluations_;
  int* energies_;
};

// A revolute joint that counts the Hessian contractions it is asked for.
class CountingHessianJoint final : public Joint {
 public:
  CountingHessianJoint(std::unique_ptr<Joint> inner, int* contractions)
      : Joint(inner->spec()), inner_(std::move(inner)), contractions_(contractions) {}
  std::string_view type_name() const override { return "counting-revolute"; }
  int num_rows() const override { return inner_->num_rows(); }
  bool is_quadratic() const override { return inner_->is_quadratic(); }

 private:
  void DoCalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const override {
    inner_->CalcResidual(in, phi);
  }
  void DoCalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const override {
    inner_->CalcJacobian(in, G);
  }
  void DoCalcGamma(const JointInput& in, Eigen::Ref<Eigen::VectorXd> gamma) const override {
    inner_->CalcGamma(in, gamma);
  }
  void DoAddHessianContraction(const JointInput& in, Eigen::Ref<const Eigen::VectorXd> mu,
                               Eigen::Ref<Eigen::MatrixXd> H) const override {
    ++*contractions_;
    inner_->AddHessianContraction(in, mu, H);
  }

  std::unique_ptr<Joint> inner_;
  int* contractions_;
};

struct Pendulum {
  Model model;
  State state;
};

// One body hinged at the world's origin about y, its centre of mass 0.5 below, swinging; the
// hinge as `wrap` makes it, and the force element given.
template <typename WrapJoint>
Pendulum MakePendulum(WrapJoint wrap, std::unique_ptr<ForceElement> element) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  const BodyIndex bob =
      builder.AddBody(Body("bob", 1.0, Vec3(0, 0, -0.5), Vec3(0.02, 0.02, 0.01).asDiagonal()));
  JointSpec spec;
  spec.name = "hinge";
  spec.type = "revolute";
  spec.bodies = {kWorld, bob};
  spec.axis = Vec3::UnitY();
  builder.AddJoint(wrap(registry.Create(spec)));
  builder.AddForceElement(std::move(element));
  builder.SetGravity(Vec3(0, 0, -9.81));
  Model model = std::move(builder).Build();
  State s(model);
  s.SetBody(bob, Mat3::Identity(), Vec3::Zero(), Vec3(0, 2.0, 0), Vec3::Zero());
  return {std::move(model), std::move(s)};
}

// The hinge counting its Hessian contractions, and the counting push.
Pendulum MakePendulum(bool velocity_dependent_push, int* evaluations, int* energies,
                      int* contractions) {
  return MakePendulum(
      [&](std::unique_ptr<Joint> hinge) {
        return std::make_unique<CountingHessianJoint>(std::move(hinge), contractions);
      },
      std::make_unique<CountingPush>(velocity_dependent_push, evaluations, energies));
}

// Without a velocity-dependent element, the force at the end of a step (x_{n+1}, t_{n+1}) is the
// one the next step starts from: one evaluation per step. With one, the end-of-step force is
// taken at a velocity estimate and the next step's at the true velocity: two.
TEST(LeaveOut, ForcesAreEvaluatedOncePerStepWhenNoElementDependsOnVelocity) {
  for (bool velocity_dependent : {false, true}) {
    int evaluations = 0, energies = 0, contractions = 0;
    Pendulum p = MakePendulum(velocity_dependent, &evaluations, &energies, &contractions);
    Rattle rattle(p.model);
    rattle.Step(&p.state, 1e-3);
    const int first = evaluations;
    for (int n = 0; n < 100; ++n) rattle.Step(&p.state, 1e-3);
    EXPECT_EQ(first, 2);
    EXPECT_EQ(evaluations - first, velocity_dependent ? 200 : 100)
        << (velocity_dependent ? "velocity-dependent" : "velocity-independent");
    EXPECT_EQ(rattle.stats().steps, 101);
  }
}

// Reusing the force must not change the trajectory: a state moved by the caller between steps
// (here: set back to the start) gets a fresh evaluation, and the same steps give the same states.
TEST(LeaveOut, AMovedStateGetsItsForceEvaluatedAfresh) {
  int evaluations = 0, energies = 0, contractions = 0;
  Pendulum p = MakePendulum(false, &evaluations, &energies, &contractions);
  const State start = p.state;
  Rattle rattle(p.model);
  for (int n = 0; n < 10; ++n) rattle.Step(&p.state, 1e-3);
  const State after_ten = p.state;
  p.state = start;
  const int before = evaluations;
  for (int n = 0; n < 10; ++n) rattle.Step(&p.state, 1e-3);
  EXPECT_EQ(evaluations - before, 11);
  EXPECT_EQ(p.state.x, after_ten.x);
  EXPECT_EQ(p.state.xdot, after_ten.xdot);
}

// RATTLE's simplified Newton and forward dynamics use only Jacobians: no Hessian contraction is
// ever formed, quadratic joints or not (the implicit integrators will ask for them).
TEST(LeaveOut, RattleAndForwardDynamicsFormNoHessian) {
  int evaluations = 0, energies = 0, contractions = 0;
  Pendulum p = MakePendulum(false, &evaluations, &energies, &contractions);
  Rattle rattle(p.model);
  for (int n = 0; n < 50; ++n) rattle.Step(&p.state, 1e-3);
  Workspace ws(p.model);
  CalcForwardDynamics(p.model, p.state, &ws);
  EXPECT_EQ(contractions, 0);
}

// Outputs are computed only when asked: Λ with WorkspaceOptions::compute_lambda, the energy error
// with RattleOptions::track_energy (both off by default).
TEST(LeaveOut, LambdaAndEnergyOnlyWhenAsked) {
  int evaluations = 0, energies = 0, contractions = 0;
  Pendulum p = MakePendulum(false, &evaluations, &energies, &contractions);
  Workspace plain(p.model);
  CalcForwardDynamics(p.model, p.state, &plain);
  EXPECT_TRUE(plain.Lambda.empty());
  WorkspaceOptions with_lambda;
  with_lambda.compute_lambda = true;
  Workspace asked(p.model, with_lambda);
  CalcForwardDynamics(p.model, p.state, &asked);
  ASSERT_EQ(asked.Lambda.size(), 1u);
  EXPECT_GT(asked.Lambda[0].norm(), 0.0);

  State s = p.state;
  Rattle quiet(p.model);
  for (int n = 0; n < 20; ++n) quiet.Step(&s, 1e-3);
  EXPECT_EQ(energies, 0);
  EXPECT_FALSE(quiet.stats().energy_defined);
  RattleOptions tracking;
  tracking.track_energy = true;
  Rattle tracked(p.model, tracking);
  s = p.state;
  for (int n = 0; n < 20; ++n) tracked.Step(&s, 1e-3);
  EXPECT_EQ(energies, 21);  // E₀ and one per step
  EXPECT_TRUE(tracked.stats().energy_defined);
}

// The rows of a joint spring-damper, counting how often their g is evaluated.
class CountingRows final : public CompliantRows {
 public:
  CountingRows(std::unique_ptr<CompliantRows> inner, int* residuals)
      : CompliantRows("counting", inner->bodies(), inner->stiffness(), inner->damping()),
        inner_(std::move(inner)),
        residuals_(residuals) {}
  int num_rows() const override { return inner_->num_rows(); }

 private:
  void DoCalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const override {
    ++*residuals_;
    inner_->CalcResidual(in, phi);
  }
  void DoCalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const override {
    inner_->CalcJacobian(in, G);
  }
  void DoCalcGamma(const JointInput& in, Eigen::Ref<Eigen::VectorXd> gamma) const override {
    inner_->CalcGamma(in, gamma);
  }

  std::unique_ptr<CompliantRows> inner_;
  int* residuals_;
};

// A spring-damper on joint 0 whose compliant rows count their residual evaluations.
class CountingSpringDamper final : public ForceElement {
 public:
  CountingSpringDamper(double stiffness, double damping, int* residuals)
      : ForceElement("counting spring-damper"),
        inner_("spring-damper", JointIndex(0), stiffness, damping, Eigen::VectorXd::Zero(1)),
        residuals_(residuals) {}
  void AddGeneralizedForce(const Model& model, const State& state,
                           Eigen::Ref<Eigen::VectorXd> f) const override {
    inner_.AddGeneralizedForce(model, state, f);
  }
  void CheckModel(const Model& model) const override { inner_.CheckModel(model); }
  bool is_conservative() const override { return inner_.is_conservative(); }
  bool depends_on_velocity() const override { return inner_.depends_on_velocity(); }
  double PotentialEnergy(const Model& model, const State& state) const override {
    return inner_.PotentialEnergy(model, state);
  }
  std::unique_ptr<CompliantRows> MakeCompliantRows(const Model& model) const override {
    return std::make_unique<CountingRows>(inner_.MakeCompliantRows(model), residuals_);
  }

 private:
  JointSpringDamper inner_;
  int* residuals_;
};

// A damper's row g = q − q₀ cancels from RATTLE's damper equations (it enters as g_{n+1} − g_n),
// so without a spring its angle is never read from the bodies; with one it is, once per step.
TEST(LeaveOut, RattleReadsADampersCoordinateOnlyWhenItHasASpring) {
  for (const double stiffness : {0.0, 20.0}) {
    int residuals = 0;
    Pendulum p = MakePendulum([](std::unique_ptr<Joint> hinge) { return hinge; },
                              std::make_unique<CountingSpringDamper>(stiffness, 0.4, &residuals));
    ASSERT_EQ(p.model.num_compliant_groups(), 1);
    Rattle rattle(p.model);
    for (int n = 0; n < 100; ++n) rattle.Step(&p.state, 1e-3);
    if (stiffness == 0.0) {
      EXPECT_EQ(residuals, 0) << "a damper alone";
    } else {
      EXPECT_EQ(residuals, 101) << "a spring: at the start and at the end of every step";
    }
  }
}

}  // namespace
}  // namespace orthodyn
