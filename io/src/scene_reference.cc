// <reference>: the scene's reference solution (scene_reference.h), read after the model, the
// initial state and the duration, against which its names, times and closed-form parameters are
// checked: a reference that cannot be measured is refused when the scene loads, not when a report
// has run.

#include "orthodyn/io/scene_reference.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "orthodyn/core/body.h"
#include "orthodyn/core/joint.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/torque_free_body.h"
#include "orthodyn/io/scene.h"
#include "scene_build.h"

namespace orthodyn::internal {
namespace {

BodyIndex ReadBody(const SceneDocument& doc, const SceneElement& e, const Model& model) {
  const std::string name = doc.String(e, "body");
  const std::optional<BodyIndex> b = model.FindBody(name);
  if (!b) doc.Fail(e, fmt::format("attribute 'body': unknown body '{}'", name));
  return *b;
}

// Increasing, distinct, in (0, duration]: the run reaches each of them in turn.
void CheckTimes(const SceneDocument& doc, const SceneElement& e, const std::vector<double>& times,
                double duration) {
  if (times.empty()) doc.Fail(e, "no measurement time (attribute 'times' is empty)");
  for (size_t i = 0; i < times.size(); ++i) {
    if (!(times[i] > 0.0) || times[i] > duration) {
      doc.Fail(e,
               fmt::format("measurement time {} is not in (0, duration = {}]", times[i], duration));
    }
    if (i > 0 && !(times[i] > times[i - 1])) {
      doc.Fail(e,
               fmt::format("measurement times must increase: {} after {}", times[i], times[i - 1]));
    }
  }
}

// The body's inertia about its centre of mass, which a closed form needs diagonal in body axes.
Vec3 DiagonalInertia(const SceneDocument& doc, const SceneElement& e, const Body& body) {
  const Mat3& J = body.inertia_G();
  const double scale = J.diagonal().cwiseAbs().maxCoeff();
  const double off = std::max({std::abs(J(0, 1)), std::abs(J(0, 2)), std::abs(J(1, 2))});
  if (!(scale > 0.0) || off > 1e-12 * scale) {
    doc.Fail(e, fmt::format("body '{}': the closed form needs an inertia about the centre of mass "
                            "that is diagonal in body axes and not zero (ixx {}, iyy {}, izz {}, "
                            "largest product {})",
                            body.name(), J(0, 0), J(1, 1), J(2, 2), off));
  }
  return J.diagonal();
}

void ReadExact(const SceneDocument& doc, const SceneElement& e, const Scene& scene,
               SceneReference* ref) {
  const std::string solution = doc.String(e, "solution");
  ref->body = ReadBody(doc, e, scene.model);
  const Body& body = scene.model.body(ref->body);
  if (solution == "symmetric-top" || solution == "torque-free-body") {
    if (e.Attribute("pivot") || e.Attribute("point")) {
      doc.Fail(e, fmt::format("attributes 'pivot' and 'point' are for simple-pendulum, not {}",
                              solution));
    }
    const Vec3 J = DiagonalInertia(doc, e, body);
    if (solution == "symmetric-top") {
      ref->solution = ExactSolution::kSymmetricTop;
      if (std::abs(J(0) - J(1)) > 1e-12 * J.maxCoeff()) {
        doc.Fail(e, fmt::format("body '{}': a symmetric top needs ixx = iyy, got {} and {}",
                                body.name(), J(0), J(1)));
      }
    } else {
      ref->solution = ExactSolution::kTorqueFreeBody;
      if (!(J(0) < J(1) && J(1) < J(2))) {
        doc.Fail(e, fmt::format("body '{}': the torque-free body needs ixx < iyy < izz, got {}, "
                                "{}, {}",
                                body.name(), J(0), J(1), J(2)));
      }
      try {  // ω₀ on the separatrix has no periodic closed form
        TorqueFreeBody(J, scene.state.AngularVelocityBody(ref->body));
      } catch (const std::invalid_argument& ex) {
        doc.Fail(e, fmt::format("body '{}': {}", body.name(), ex.what()));
      }
    }
    return;
  }
  if (solution != "simple-pendulum") {
    doc.Fail(e, fmt::format("unknown solution '{}' (known: symmetric-top, torque-free-body, "
                            "simple-pendulum)",
                            solution));
  }
  ref->solution = ExactSolution::kSimplePendulum;
  ref->pivot = doc.Vector(e, "pivot");
  ref->point = doc.Vector(e, "point", Vec3::Zero());
  const Vec3 g = scene.model.gravity();
  const Vec3 r0 = scene.state.R(ref->body) * ref->point + scene.state.a(ref->body) - ref->pivot;
  const Mat34 Xdot = scene.state.Xdot(ref->body);
  const Vec3 v0 = Xdot.leftCols<3>() * ref->point + Xdot.col(3);
  if (g.norm() == 0.0) doc.Fail(e, "simple-pendulum: the scene has no gravity");
  if (r0.norm() == 0.0) doc.Fail(e, "simple-pendulum: the point starts at the pivot (length 0)");
  if (v0.norm() != 0.0) {
    doc.Fail(e, fmt::format("simple-pendulum: the closed form is released at rest; the point "
                            "starts at speed {}",
                            v0.norm()));
  }
  if (r0.cross(g).norm() == 0.0 && r0.dot(g) < 0.0) {
    doc.Fail(e, "simple-pendulum: the point starts straight above the pivot (infinite period)");
  }
}

ReferenceValue ReadValue(const SceneDocument& doc, const SceneElement& e, const Scene& scene,
                         const JointSpace& space) {
  doc.CheckChildren(e, {});
  ReferenceValue v;
  v.t = doc.Number(e, "t");
  std::vector<double> numbers;
  if (e.Attribute("joint")) {
    doc.CheckAttributes(e, {"t", "joint", "q"});
    v.quantity = ReferenceValue::Quantity::kJointPosition;
    const std::string name = doc.String(e, "joint");
    const std::optional<JointIndex> j = scene.model.FindJoint(name);
    if (!j) doc.Fail(e, fmt::format("attribute 'joint': unknown joint '{}'", name));
    if (space.position_offset(*j) < 0 || scene.model.joint(*j).num_positions() == 0) {
      doc.Fail(e, fmt::format("joint '{}' is not a tree joint with coordinates (a loop closure "
                              "has no q of its own)",
                              name));
    }
    v.joint = *j;
    numbers = doc.Numbers(e, "q");
    const int nq = scene.model.joint(*j).num_positions();
    if (static_cast<int>(numbers.size()) != nq) {
      doc.Fail(e, fmt::format("attribute 'q': joint '{}' has {} positions, got {} numbers", name,
                              nq, numbers.size()));
    }
  } else if (e.Attribute("position")) {
    doc.CheckAttributes(e, {"t", "body", "point", "position"});
    v.quantity = ReferenceValue::Quantity::kPointPosition;
    v.body = ReadBody(doc, e, scene.model);
    v.point = doc.Vector(e, "point", Vec3::Zero());
    const Vec3 p = doc.Vector(e, "position");
    numbers.assign(p.data(), p.data() + 3);
  } else if (e.Attribute("omega")) {
    doc.CheckAttributes(e, {"t", "body", "axis", "omega"});
    v.quantity = ReferenceValue::Quantity::kAngularVelocity;
    v.body = ReadBody(doc, e, scene.model);
    const std::string axis = doc.String(e, "axis");
    if (axis != "x" && axis != "y" && axis != "z") {
      doc.Fail(e, fmt::format("attribute 'axis' = '{}': expected x, y or z", axis));
    }
    v.axis = axis[0] - 'x';
    numbers.push_back(doc.Number(e, "omega"));
  } else {
    doc.Fail(e,
             "a value needs 'joint' and 'q', 'body' and 'position', or 'body', 'axis' and "
             "'omega'");
  }
  v.value =
      Eigen::Map<const Eigen::VectorXd>(numbers.data(), static_cast<Eigen::Index>(numbers.size()));
  return v;
}

void ReadPublished(const SceneDocument& doc, const SceneElement& e, const Scene& scene,
                   SceneReference* ref) {
  const std::string error = doc.OptionalString(e, "error").value_or("absolute");
  if (error != "absolute" && error != "relative") {
    doc.Fail(e, fmt::format("attribute 'error' = '{}': expected absolute or relative", error));
  }
  ref->relative = error == "relative";
  const JointSpace space(scene.model, JointSpaceOptions{true});
  for (const SceneElement* v : Children(e, "value")) {
    ref->values.push_back(ReadValue(doc, *v, scene, space));
    ref->times.push_back(ref->values.back().t);
  }
  if (ref->values.empty()) doc.Fail(e, "a published reference needs at least one <value>");
  std::sort(ref->times.begin(), ref->times.end());
  ref->times.erase(std::unique(ref->times.begin(), ref->times.end()), ref->times.end());
}

void ReadCpu(const SceneDocument& doc, const SceneElement& e, SceneReference* ref) {
  doc.CheckAttributes(e, {"integrator", "seconds", "error"});
  doc.CheckChildren(e, {});
  PublishedCpu cpu;
  cpu.integrator = doc.String(e, "integrator");
  cpu.seconds = doc.Number(e, "seconds");
  cpu.error = doc.Number(e, "error");
  if (!(cpu.seconds > 0.0) || !(cpu.error >= 0.0)) {
    doc.Fail(e, fmt::format("seconds must be > 0 and error >= 0, got {} and {}", cpu.seconds,
                            cpu.error));
  }
  ref->cpu.push_back(cpu);
}

}  // namespace

void ReadReference(const SceneDocument& doc, Scene* scene) {
  const SceneElement* e = doc.root().FirstChildElement("reference");
  if (e == nullptr) return;
  SceneReference& ref = scene->reference;
  const std::string kind = doc.String(*e, "kind");
  ref.source = doc.String(*e, "source");
  ref.measure = doc.String(*e, "measure");
  for (const SceneElement* c : Children(*e, "cpu")) ReadCpu(doc, *c, &ref);
  const std::vector<const SceneElement*> selfs = Children(*e, "self");
  if (kind == "published") {
    ref.kind = SceneReferenceKind::kPublished;
    doc.CheckAttributes(*e, {"kind", "source", "measure", "error"});
    doc.CheckChildren(*e, {"cpu", "value"});
    ReadPublished(doc, *e, *scene, &ref);
  } else if (kind == "exact" || kind == "self") {
    ref.times = doc.Numbers(*e, "times");
    if (kind == "exact") {
      ref.kind = SceneReferenceKind::kExact;
      doc.CheckAttributes(
          *e, {"kind", "source", "measure", "times", "solution", "body", "point", "pivot"});
      doc.CheckChildren(*e, {"cpu"});
      ReadExact(doc, *e, *scene, &ref);
    } else {
      ref.kind = SceneReferenceKind::kSelf;
      doc.CheckAttributes(*e, {"kind", "source", "measure", "times"});
      doc.CheckChildren(*e, {"cpu", "self"});
      if (selfs.size() != 1) {
        doc.Fail(*e, fmt::format("a self reference needs exactly one <self> (its integrator and "
                                 "setting), got {}",
                                 selfs.size()));
      }
      ReadIntegrator(doc, *selfs[0], &ref.self);
    }
  } else {
    doc.Fail(*e, fmt::format("attribute 'kind' = '{}': expected exact, published or self", kind));
  }
  CheckTimes(doc, *e, ref.times, scene->duration);
}

}  // namespace orthodyn::internal

namespace orthodyn {

const char* SceneReferenceKindName(SceneReferenceKind kind) {
  switch (kind) {
    case SceneReferenceKind::kExact:
      return "exact";
    case SceneReferenceKind::kPublished:
      return "published";
    case SceneReferenceKind::kSelf:
      return "self (the scene at a much tighter setting)";
    case SceneReferenceKind::kNone:
      break;
  }
  return "none";
}

}  // namespace orthodyn
