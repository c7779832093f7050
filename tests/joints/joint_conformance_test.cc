// The conformance suite tested on itself: a joint with one planted error must fail exactly the
// checks that look at what was broken, and a correct joint must pass them all.

#include <gtest/gtest.h>
#include <orthodyn/testing/joint_conformance.h>

#include <memory>
#include <string>

#include "joints/joint_test_util.h"
#include "orthodyn/joints/revolute.h"

namespace orthodyn {
namespace {

enum class Fault {
  kNone,
  kJacobian,             // one entry of G off
  kJacobianOffManifold,  // G off by a multiple of Φ: right on the manifold only
  kGamma,                // γ off
  kHessian,              // a symmetric pair of H entries off
  kHessianOverwrites,    // H = … instead of H += …
  kPositions,            // q off
  kVelocityMap,          // V scaled
  kBias,                 // bias off
};

// A revolute joint with one planted error (a Joint that delegates to a RevoluteJoint).
class FaultyJoint final : public Joint {
 public:
  FaultyJoint(const JointSpec& spec, Fault fault)
      : Joint(spec), inner_(std::make_unique<RevoluteJoint>(spec)), fault_(fault) {}
  std::string_view type_name() const override { return "test.faulty"; }
  int num_rows() const override { return inner_->num_rows(); }
  bool is_quadratic() const override { return inner_->is_quadratic(); }
  int num_positions() const override { return 1; }
  int num_velocities() const override { return 1; }

 private:
  void DoCalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const override {
    inner_->CalcResidual(in, phi);
  }
  void DoCalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const override {
    inner_->CalcJacobian(in, G);
    if (fault_ == Fault::kJacobian) G(3, 14) += 1e-3;
    if (fault_ == Fault::kJacobianOffManifold) {
      Eigen::VectorXd phi(num_rows());
      inner_->CalcResidual(in, phi);
      G(3, 14) += phi(3);
    }
  }
  void DoCalcGamma(const JointInput& in, Eigen::Ref<Eigen::VectorXd> gamma) const override {
    inner_->CalcGamma(in, gamma);
    if (fault_ == Fault::kGamma) gamma(4) += 1e-2;
  }
  void DoAddHessianContraction(const JointInput& in, Eigen::Ref<const Eigen::VectorXd> mu,
                               Eigen::Ref<Eigen::MatrixXd> H) const override {
    if (fault_ == Fault::kHessianOverwrites) H.setZero();
    inner_->AddHessianContraction(in, mu, H);
    if (fault_ == Fault::kHessian) {
      H(13, 20) += 1e-3 * mu(3);
      H(20, 13) += 1e-3 * mu(3);
    }
  }
  void DoCalcPositions(const JointInput& in, Eigen::Ref<Eigen::VectorXd> q) const override {
    inner_->CalcPositions(in, q);
    if (fault_ == Fault::kPositions) q(0) += 1e-6;
  }
  void DoCalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const override {
    inner_->CalcVelocityMap(in, V);
    if (fault_ == Fault::kVelocityMap) V *= 1.001;
  }
  void DoCalcVelocityMapBias(const JointInput& in,
                             Eigen::Ref<Eigen::VectorXd> bias) const override {
    inner_->CalcVelocityMapBias(in, bias);
    if (fault_ == Fault::kBias) bias(0) += 1e-3;
  }
  void DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q, Mat34* X_JpJc) const override {
    inner_->CalcRelativePose(q, X_JpJc);
  }
  void DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd> q,
                              Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                              Vec3* pdot_rel) const override {
    inner_->CalcRelativeVelocity(q, v, omega_rel, pdot_rel);
  }

  std::unique_ptr<RevoluteJoint> inner_;
  Fault fault_;
};

testing::JointConformanceReport Check(Fault fault) {
  testing::JointConformanceOptions options;
  options.num_samples = 3;
  return testing::CheckJointConformance(
      [fault](const JointSpec& spec) { return std::make_unique<FaultyJoint>(spec, fault); },
      testing::GeneralSpec("test.faulty", "planted"), options);
}

TEST(JointConformanceSuite, PassesACorrectJoint) {
  const testing::JointConformanceReport report = Check(Fault::kNone);
  EXPECT_TRUE(report.passed()) << report.Summary();
  for (const char* name :
       {"phi", "G_xdot", "G_fd", "G_fd_off", "gamma_fd", "gamma_fd_off", "nu_fd", "hessian_fd",
        "hessian_fd_off", "hessian_sym", "hessian_adds", "hessian_const", "gamma_hessian", "rank",
        "positions", "velocity_map", "bias_fd_V", "bias_traj"}) {
    EXPECT_EQ(report.checks.count(name), 1u) << name << " did not run";
  }
}

struct PlantedCase {
  Fault fault;
  std::vector<std::string> must_fail;
  std::vector<std::string> must_pass;
};

TEST(JointConformanceSuite, CatchesEachPlantedError) {
  const PlantedCase cases[] = {
      {Fault::kJacobian, {"G_fd", "G_fd_off"}, {"phi", "gamma_fd", "positions"}},
      {Fault::kJacobianOffManifold, {"G_fd_off"}, {"G_fd", "phi", "gamma_fd"}},
      {Fault::kGamma, {"gamma_fd", "gamma_fd_off", "gamma_hessian"}, {"G_fd", "hessian_fd"}},
      {Fault::kHessian, {"hessian_fd", "hessian_fd_off", "gamma_hessian"}, {"G_fd", "gamma_fd"}},
      {Fault::kHessianOverwrites, {"hessian_adds"}, {"hessian_fd", "G_fd"}},
      {Fault::kPositions, {"positions"}, {"velocity_map", "bias_traj"}},
      {Fault::kVelocityMap, {"velocity_map"}, {"positions", "G_fd"}},
      {Fault::kBias, {"bias_fd_V", "bias_traj"}, {"velocity_map", "positions"}},
  };
  for (const PlantedCase& c : cases) {
    SCOPED_TRACE(static_cast<int>(c.fault));
    const testing::JointConformanceReport report = Check(c.fault);
    EXPECT_TRUE(report.exceptions.empty()) << report.Summary();
    for (const std::string& name : c.must_fail) {
      EXPECT_TRUE(report.Failed(name)) << name << " missed the planted error\n" << report.Summary();
    }
    for (const std::string& name : c.must_pass) {
      EXPECT_FALSE(report.Failed(name)) << name << " failed without cause\n" << report.Summary();
    }
  }
}

TEST(JointConformanceSuite, ReportsWhatAFactoryThrows) {
  const testing::JointConformanceReport report = testing::CheckJointConformance(
      [](const JointSpec& spec) -> std::unique_ptr<Joint> {
        JointSpec bad = spec;
        bad.axis = Vec3::Zero();
        return std::make_unique<RevoluteJoint>(bad);
      },
      testing::GeneralSpec("revolute", "broken"));
  EXPECT_FALSE(report.passed());
  ASSERT_FALSE(report.exceptions.empty());
  EXPECT_NE(report.exceptions.front().find("joint 'broken'"), std::string::npos);
}

}  // namespace
}  // namespace orthodyn
