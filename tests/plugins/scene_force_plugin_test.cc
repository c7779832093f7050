// A plugin's force element in a scene (<force type="acme.linear_drag">, examples/drag_plugin): the
// scene loads the plugin, makes the element through JointRegistry::CreateForceElement, and the
// integrators apply it like a built-in one.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/io/scene.h"
#include "orthodyn/io/scene_reference.h"
#include "orthodyn/joints/registry.h"

namespace orthodyn {
namespace {

std::string DragScene(const std::string& force) {
  return std::string("<scene>\n<plugin library='") + ORTHODYN_TEST_DRAG_PLUGIN +
         "'/>\n"
         "<body name='ball' mass='2' xyz='0 0 10'><inertia ixx='0.1' iyy='0.2' "
         "izz='0.25'/></body>\n" +
         force +
         "\n<integrator name='dopri5' rtol='1e-11' atol='1e-13'/>\n"
         "<duration value='2'/>\n</scene>";
}

void ExpectSceneError(const std::string& xml, const std::string& start) {
  JointRegistry registry = JointRegistry::WithBuiltins();
  try {
    LoadSceneString(xml, registry, "drag.xml");
    ADD_FAILURE() << "no exception";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), ::testing::StartsWith(start));
  }
}

// A body falling under gravity against linear drag at its centre: m v̇ = −m g − c v, so
// v(t) = −(m g / c)(1 − e^(−c t / m)) and z(t) = z₀ − (m g / c) t + (m² g / c²)(1 − e^(−c t / m)).
// dopri5 at rtol 1e-11 on numbers of order 10 leaves about 1e-9.
TEST(SceneForcePlugin, LinearDragGivesTheExponentialApproachToTerminalVelocity) {
  JointRegistry registry = JointRegistry::WithBuiltins();
  Scene scene = LoadSceneString(DragScene("<force name='air' type='acme.linear_drag' bodies='ball'>"
                                          "<param name='coefficient' value='0.5'/></force>"),
                                registry, "drag.xml");
  ASSERT_EQ(scene.model.force_elements().size(), 2u);  // gravity and the drag
  EXPECT_TRUE(registry.ContainsForceElement("acme.linear_drag"));
  const std::unique_ptr<Integrator> integrator = MakeSceneIntegrator(scene.model, scene.integrator);
  integrator->Advance(&scene.state, scene.duration, scene.integrator.h);

  const double m = 2.0, c = 0.5, g = 9.81, t = 2.0;
  const double decay = 1.0 - std::exp(-c * t / m);
  const double v_exact = -(m * g / c) * decay;
  const double z_exact = 10.0 - (m * g / c) * t + (m * m * g / (c * c)) * decay;
  const BodyIndex ball(0);
  EXPECT_NEAR(scene.state.Xdot(ball)(2, 3), v_exact, 1e-8);
  EXPECT_NEAR(scene.state.a(ball).z(), z_exact, 1e-8);
  EXPECT_NEAR(scene.state.a(ball).x(), 0.0, 1e-12);
}

// Drag at a point off the centre of mass: its generalized force must do the virtual work of the
// point force, tr(F Ẋᵀ) = fᵀ v_p = −c |v_p|², for any velocity (a spinning, moving body).
TEST(SceneForcePlugin, DragOffTheCentreDoesThePowerOfThePointForce) {
  JointRegistry registry = JointRegistry::WithBuiltins();
  const Scene scene = LoadSceneString(
      DragScene("<force name='air' type='acme.linear_drag' bodies='ball'>"
                "<param name='coefficient' value='0.5'/><param name='point' value='0.3 -0.2 0.1'/>"
                "</force>"),
      registry, "drag.xml");
  State state = scene.state;
  const BodyIndex ball(0);
  const Vec3 omega(1.0, -2.0, 0.5), v(0.3, 0.4, -1.0);
  Eigen::Map<Mat34>(state.xdot.data()) << Skew(omega) * state.R(ball), v;
  const ForceElement* found = nullptr;
  for (const auto& element : scene.model.force_elements()) {
    if (element->name() == "air") found = element.get();
  }
  ASSERT_NE(found, nullptr);
  const ForceElement& drag = *found;
  EXPECT_TRUE(drag.depends_on_velocity());
  Eigen::VectorXd f = Eigen::VectorXd::Zero(scene.model.num_coordinates());
  drag.AddGeneralizedForce(scene.model, state, f);
  const Vec3 p(0.3, -0.2, 0.1);
  const Vec3 v_p = state.Xdot(ball).leftCols<3>() * p + state.Xdot(ball).col(3);
  const double power = f.dot(state.xdot);
  EXPECT_NEAR(power, -0.5 * v_p.squaredNorm(), 1e-14 * v_p.squaredNorm());
}

TEST(SceneForcePlugin, AnUnknownForceTypeNamesTheFileLineAndTheRegisteredTypes) {
  ExpectSceneError(DragScene("<force name='air' type='acme.drag' bodies='ball'/>"),
                   "drag.xml:4: force 'air': unknown force element type 'acme.drag' "
                   "(registered: acme.linear_drag;");
}

TEST(SceneForcePlugin, ThePluginsOwnCheckComesWithTheFileAndLine) {
  ExpectSceneError(DragScene("<force name='air' type='acme.linear_drag' bodies='ball'>"
                             "<param name='coefficient' value='-1'/></force>"),
                   "drag.xml:4: force element 'air': attribute 'coefficient' = -1: must be >= 0");
  ExpectSceneError(DragScene("<force name='air' type='acme.linear_drag' bodies='ball'/>"),
                   "drag.xml:4: force element 'air': missing attribute 'coefficient'");
  ExpectSceneError(DragScene("<force name='air' type='acme.linear_drag' bodies='bal'>"
                             "<param name='coefficient' value='1'/></force>"),
                   "drag.xml:4: force 'air': attribute 'bodies': unknown body or link 'bal'");
}

TEST(SceneForcePlugin, ForceTypesNeedAVendorPrefix) {
  JointRegistry registry;
  const ForceElementFactory factory = [](const ForceElementSpec&, const ModelBuilder&) {
    return std::unique_ptr<ForceElement>();
  };
  EXPECT_THROW(registry.RegisterForceElement("drag", factory), std::invalid_argument);
  registry.RegisterForceElement("acme.null", factory);
  EXPECT_THROW(registry.RegisterForceElement("acme.null", factory), std::invalid_argument);
  ForceElementSpec spec;
  spec.name = "n";
  spec.type = "acme.null";
  EXPECT_THROW(registry.CreateForceElement(spec, ModelBuilder()), std::logic_error);
}

}  // namespace
}  // namespace orthodyn
