#include "orthodyn/core/invariants.h"

#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"

namespace orthodyn {

double KineticEnergy(const Model& model, const State& state) {
  double T = 0.0;
  for (int i = 0; i < model.num_bodies(); ++i) {
    const BodyIndex b(i);
    const Mat34 Xdot = state.Xdot(b);
    T += 0.5 * (Xdot * model.body(b).N() * Xdot.transpose()).trace();
  }
  return T;
}

std::optional<double> PotentialEnergy(const Model& model, const State& state) {
  double V = 0.0;
  for (const auto& element : model.force_elements()) {
    if (!element->is_conservative()) return std::nullopt;
    V += element->PotentialEnergy(model, state);
  }
  return V;
}

std::optional<double> TotalEnergy(const Model& model, const State& state) {
  const std::optional<double> V = PotentialEnergy(model, state);
  if (!V) return std::nullopt;
  return KineticEnergy(model, state) + *V;
}

Vec3 LinearMomentum(const Model& model, const State& state) {
  Vec3 p = Vec3::Zero();
  for (int i = 0; i < model.num_bodies(); ++i) {
    const BodyIndex b(i);
    p += state.Xdot(b) * model.body(b).N().col(3);
  }
  return p;
}

Vec3 AngularMomentum(const Model& model, const State& state) {
  Vec3 L = Vec3::Zero();
  for (int i = 0; i < model.num_bodies(); ++i) {
    const BodyIndex b(i);
    const Mat3 A = state.Xdot(b) * model.body(b).N() * state.X(b).transpose();
    L += 2.0 * Vee(A);  // Vee takes the skew part ½ (A − Aᵀ)
  }
  return L;
}

}  // namespace orthodyn
