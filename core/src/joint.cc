#include "orthodyn/core/joint.h"

#include <fmt/format.h>

#include <stdexcept>

#include "orthodyn/core/error.h"

namespace orthodyn {

Joint::Joint(JointSpec spec) : spec_(std::move(spec)) {}
Joint::~Joint() = default;

void Joint::CalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const {
  ORTHODYN_DEMAND(phi.size() == num_rows());
  DoCalcResidual(in, phi);
}

void Joint::CalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const {
  ORTHODYN_DEMAND(G.rows() == num_rows() && G.cols() == kBodyCoords * num_bodies());
  DoCalcJacobian(in, G);
}

void Joint::CalcNu(const JointInput& in, Eigen::Ref<Eigen::VectorXd> nu) const {
  ORTHODYN_DEMAND(nu.size() == num_rows());
  DoCalcNu(in, nu);
}

void Joint::CalcGamma(const JointInput& in, Eigen::Ref<Eigen::VectorXd> gamma) const {
  ORTHODYN_DEMAND(gamma.size() == num_rows() && in.xdot != nullptr);
  DoCalcGamma(in, gamma);
}

void Joint::AddHessianContraction(const JointInput& in, Eigen::Ref<const Eigen::VectorXd> mu,
                                  Eigen::Ref<Eigen::MatrixXd> H) const {
  ORTHODYN_DEMAND(mu.size() == num_rows());
  ORTHODYN_DEMAND(H.rows() == kBodyCoords * num_bodies() && H.cols() == H.rows());
  DoAddHessianContraction(in, mu, H);
}

void Joint::DoCalcNu(const JointInput&, Eigen::Ref<Eigen::VectorXd> nu) const { nu.setZero(); }

void Joint::DoAddHessianContraction(const JointInput&, Eigen::Ref<const Eigen::VectorXd>,
                                    Eigen::Ref<Eigen::MatrixXd>) const {
  throw std::logic_error(fmt::format("joint '{}' (type '{}') does not provide its Hessian", name(),
                                     type_name()));
}

}  // namespace orthodyn
