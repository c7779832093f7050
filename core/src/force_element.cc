#include "orthodyn/core/force_element.h"

#include <fmt/format.h>

#include "orthodyn/core/compliant_rows.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"

namespace orthodyn {

ForceElement::~ForceElement() = default;

std::unique_ptr<CompliantRows> ForceElement::MakeCompliantRows(const Model&) const {
  return nullptr;
}

void Gravity::AddGeneralizedForce(const Model& model, const State&,
                                  Eigen::Ref<Eigen::VectorXd> f) const {
  for (int i = 0; i < model.num_bodies(); ++i) {
    const Eigen::Matrix<double, 1, 4> n = model.body(BodyIndex(i)).N().row(3);
    Eigen::Map<Mat34>(f.data() + kBodyCoords * i).noalias() += g_ * n;
  }
}

double Gravity::PotentialEnergy(const Model& model, const State& state) const {
  double V = 0.0;
  for (int i = 0; i < model.num_bodies(); ++i) {
    const BodyIndex b(i);
    const Vec4 n = model.body(b).N().col(3);  // m [c; 1]: X n is m times the centre of mass
    V -= g_.dot(state.X(b) * n);
  }
  return V;
}

BodyWrench::BodyWrench(std::string name, BodyIndex body, const Vec3& point, const Vec3& force,
                       const Vec3& torque)
    : ForceElement(std::move(name)), body_(body), point_(point), force_(force), torque_(torque) {
  if (!point.allFinite() || !force.allFinite() || !torque.allFinite()) {
    throw ModelError(
        fmt::format("BodyWrench(): force element '{}': point, force or torque is not "
                    "finite",
                    this->name()));
  }
}

void BodyWrench::AddGeneralizedForce(const Model&, const State& state,
                                     Eigen::Ref<Eigen::VectorXd> f) const {
  Eigen::Map<Mat34> F(f.data() + kBodyCoords * body_.value());
  F.noalias() += force_ * Homogeneous(point_).transpose();
  // Only the skew part of Q Rᵀ does work on rotations; ½ j(τ) R is the part that gives torque τ.
  F.leftCols<3>().noalias() += 0.5 * Skew(torque_) * state.R(body_);
}

}  // namespace orthodyn
