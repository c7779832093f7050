#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

class Model;
struct State;
class CompliantRows;

/// How an element that can be written either way enters the equations of motion (DESIGN §4).
enum class ForcePath {
  /// As rows of the saddle-point system with a compliance (CompliantRows): stable at any step,
  /// however stiff; the integrators that support it (RATTLE) solve for the force implicitly.
  kCompliant,
  /// As a force evaluated from the state: exact in forward dynamics, cheapest for soft elements,
  /// but an explicit step is stable only while h·√(k/m) < 2 and h·d/m < 2.
  kExplicit,
};

/// A force acting on the bodies, as the generalized force F = [Q | L] per body (3×4, defined by the
/// virtual work tr(F δXᵀ); DESIGN §1), stacked like x. Only the elements a model has are evaluated.
class ORTHODYN_EXPORT ForceElement {
 public:
  virtual ~ForceElement();
  explicit ForceElement(std::string name) : name_(std::move(name)) {}
  ForceElement(const ForceElement&) = delete;
  ForceElement& operator=(const ForceElement&) = delete;

  const std::string& name() const { return name_; }
  /// f += vec(F) for every body this element acts on. f has 12 · num_bodies entries.
  virtual void AddGeneralizedForce(const Model& model, const State& state,
                                   Eigen::Ref<Eigen::VectorXd> f) const = 0;
  /// True when the force is −∂V/∂x for the potential below, so that energy is conserved.
  virtual bool is_conservative() const { return false; }
  /// True when the force depends on ẋ (dampers); integrators then evaluate it at a velocity
  /// estimate of the right order.
  virtual bool depends_on_velocity() const { return false; }
  /// Called by ModelBuilder::Build(): checks indices and sizes against the finished model.
  /// @throws ModelError naming the element.
  virtual void CheckModel(const Model&) const {}
  /// V(x), meaningful when is_conservative().
  virtual double PotentialEnergy(const Model&, const State&) const { return 0.0; }
  /// The element as compliant rows when it takes ForcePath::kCompliant, else null (the default:
  /// most elements are only explicit). Called once by ModelBuilder::Build(), after CheckModel.
  virtual std::unique_ptr<CompliantRows> MakeCompliantRows(const Model& model) const;

 private:
  std::string name_;
};

/// Uniform gravity g on every body: F += g nᵀ with nᵀ = [m cᵀ, m], the last row of N.
class ORTHODYN_EXPORT Gravity final : public ForceElement {
 public:
  explicit Gravity(const Vec3& g) : ForceElement("gravity"), g_(g) {}
  const Vec3& g() const { return g_; }
  void AddGeneralizedForce(const Model& model, const State& state,
                           Eigen::Ref<Eigen::VectorXd> f) const override;
  bool is_conservative() const override { return true; }
  /// V = −Σ m gᵀ (centre of mass).
  double PotentialEnergy(const Model& model, const State& state) const override;

 private:
  Vec3 g_;
};

/// A constant wrench on one body: a world force applied at a body point, and a world torque.
/// F += f p̃ᵀ + [½ j(τ) R | 0].
class ORTHODYN_EXPORT BodyWrench final : public ForceElement {
 public:
  /// @param point the application point, body coordinates (m)
  /// @param force world axes (N); @param torque world axes (N m)
  BodyWrench(std::string name, BodyIndex body, const Vec3& point, const Vec3& force,
             const Vec3& torque);
  BodyIndex body() const { return body_; }
  void AddGeneralizedForce(const Model& model, const State& state,
                           Eigen::Ref<Eigen::VectorXd> f) const override;

 private:
  BodyIndex body_;
  Vec3 point_, force_, torque_;
};

}  // namespace orthodyn
