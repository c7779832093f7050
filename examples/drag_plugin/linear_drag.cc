// acme.linear_drag — an example force-element plugin: viscous drag on one point of a body,
// f = −c v_p, with v_p = ȧ + Ṙ p the world velocity of the body point p.
//
//   <plugin library="libacme_drag.so"/>
//   <force name="air" type="acme.linear_drag" bodies="ball">
//     <param name="coefficient" value="0.5"/>      <!-- c, N s/m, >= 0 -->
//     <param name="point" value="0 0 0.1"/>        <!-- in the named frame; the centre of mass
//                                                       when absent -->
//   </force>
//
// A world force f at the body point p does the virtual work fᵀ(δR p + δa) = tr(f p̃ᵀ δXᵀ) with
// p̃ = [p; 1], so its generalized force is F = f p̃ᵀ (DESIGN §1), as orthodyn's BodyWrench.

#include <fmt/format.h>
#include <orthodyn/core/error.h>
#include <orthodyn/core/force_element.h>
#include <orthodyn/core/model.h>
#include <orthodyn/core/state.h>
#include <orthodyn/joints/plugin.h>

#include <memory>
#include <optional>
#include <utility>

namespace acme {
namespace {

using orthodyn::BodyIndex;
using orthodyn::ForceElementSpec;
using orthodyn::kBodyCoords;
using orthodyn::Mat34;
using orthodyn::Vec3;

class LinearDrag final : public orthodyn::ForceElement {
 public:
  LinearDrag(std::string name, BodyIndex body, std::optional<Vec3> point, double coefficient)
      : ForceElement(std::move(name)), body_(body), point_(point), coefficient_(coefficient) {}

  void AddGeneralizedForce(const orthodyn::Model& model, const orthodyn::State& state,
                           Eigen::Ref<Eigen::VectorXd> f) const override {
    const Vec3 p = point_ ? *point_ : model.body(body_).com();
    const Eigen::Map<const Mat34> X_dot = state.Xdot(body_);
    const Vec3 v_p = X_dot.leftCols<3>() * p + X_dot.col(3);
    Eigen::Map<Mat34> F(f.data() + kBodyCoords * body_.value());
    F.leftCols<3>().noalias() -= coefficient_ * v_p * p.transpose();
    F.col(3).noalias() -= coefficient_ * v_p;
  }
  bool depends_on_velocity() const override { return true; }

 private:
  BodyIndex body_;
  std::optional<Vec3> point_;  // body coordinates; the centre of mass when empty
  double coefficient_;
};

std::unique_ptr<orthodyn::ForceElement> MakeLinearDrag(const ForceElementSpec& spec,
                                                       const orthodyn::ModelBuilder&) {
  if (spec.bodies.size() != 1 || !spec.joints.empty()) {
    throw orthodyn::ModelError(
        fmt::format("{}: acme.linear_drag acts on exactly one body (given "
                    "{} bodies and {} joints)",
                    spec.Label(), spec.bodies.size(), spec.joints.size()));
  }
  if (spec.bodies[0] == orthodyn::kWorld) {
    throw orthodyn::ModelError(
        fmt::format("{}: the world does not move; name a body", spec.Label()));
  }
  const double c = spec.DoubleAttribute("coefficient");
  if (c < 0.0) {
    throw orthodyn::ModelError(
        fmt::format("{}: attribute 'coefficient' = {}: must be >= 0", spec.Label(), c));
  }
  std::optional<Vec3> point;
  if (spec.HasAttribute("point")) {
    const Mat34 X_BF = spec.body_frames.empty() ? Mat34::Identity() : spec.body_frames[0];
    point = X_BF.leftCols<3>() * spec.Vec3Attribute("point") + X_BF.col(3);
  }
  return std::make_unique<LinearDrag>(spec.name, spec.bodies[0], point, c);
}

}  // namespace
}  // namespace acme

ORTHODYN_JOINT_PLUGIN(registry) {
  registry.RegisterForceElement("acme.linear_drag", acme::MakeLinearDrag);
}
