// <body> and <joint>: the scene's own bodies (particles among them) and joints of every registered
// type, between scene bodies, URDF links and the world.

#include <fmt/format.h>

#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "orthodyn/core/body.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/joint_spec.h"
#include "orthodyn/io/scene_error.h"
#include "orthodyn/joints/registry.h"
#include "scene_build.h"

namespace orthodyn::internal {
namespace {

Mat34 Compose(const Mat34& X_AB, const Mat34& X_BC) {
  Mat34 X_AC;
  X_AC.leftCols<3>() = X_AB.leftCols<3>() * X_BC.leftCols<3>();
  X_AC.col(3) = X_AB.leftCols<3>() * X_BC.col(3) + X_AB.col(3);
  return X_AC;
}

// J_G in body axes from <inertia>: the moments in the inertia frame (rpy) about the centre of
// mass (com), as URDF's <inertial> writes them.
Mat3 ReadInertia(const SceneDocument& doc, const SceneElement& e, Vec3* com) {
  doc.CheckAttributes(e, {"com", "rpy", "ixx", "iyy", "izz", "ixy", "ixz", "iyz"});
  doc.CheckChildren(e, {});
  *com = doc.Vector(e, "com", Vec3::Zero());
  Mat3 J;
  const double ixy = doc.Number(e, "ixy", 0.0), ixz = doc.Number(e, "ixz", 0.0),
               iyz = doc.Number(e, "iyz", 0.0);
  J << doc.Number(e, "ixx"), ixy, ixz, ixy, doc.Number(e, "iyy"), iyz, ixz, iyz,
      doc.Number(e, "izz");
  const Mat3 R = doc.Pose(e).leftCols<3>();  // the inertia frame in body axes
  return R * J * R.transpose();
}

}  // namespace

void AddBodies(SceneBuild* build) {
  const SceneDocument& doc = build->doc;
  for (const SceneElement* e : Children(doc.root(), "body")) {
    doc.CheckAttributes(*e, {"name", "mass", "xyz", "rpy", "omega", "v"});
    doc.CheckChildren(*e, {"inertia"});
    const std::string name = doc.String(*e, "name");
    if (name == "world") doc.Fail(*e, "'world' is the ground's name, not a body's");
    if (build->HasFrame(name)) {
      doc.Fail(*e, "duplicate name: a body or an included URDF link has this name already");
    }
    const double mass = doc.Number(*e, "mass");
    if (mass <= 0.0) {
      doc.Fail(*e, fmt::format("mass {} is not positive (a body needs mass > 0)", mass));
    }
    const std::vector<const SceneElement*> inertias = Children(*e, "inertia");
    if (inertias.size() > 1) doc.Fail(*inertias[1], "a <body> has at most one <inertia>");
    // A particle: no <inertia>, no rotational inertia (body.h accepts zero principal moments).
    Vec3 com = Vec3::Zero();
    const Mat3 J = inertias.empty() ? Mat3::Zero() : ReadInertia(doc, *inertias[0], &com);
    if (!inertias.empty()) {
      const PrincipalMoments moments = ComputePrincipalMoments(J);
      if (!moments.is_physical()) {
        doc.Fail(
            *inertias[0],
            fmt::format("inertia of body '{}' is not physical ({}: {})", name, moments.ToString(),
                        moments.has_negative() ? "a negative principal moment"
                                               : "the triangle inequality fails"));
      }
    }
    BodyIndex b;
    try {
      Body body(name, mass, com, J);
      if (!inertias.empty()) {
        for (const std::string& w : body.warnings()) {
          build->warnings.push_back(fmt::format("{}: {}", doc.Label(*e), w));
        }
      }
      b = build->builder.AddBody(std::move(body));
    } catch (const std::exception& ex) {
      doc.Fail(*e, ex.what());
    }
    SceneBodyStart start;
    start.element = e;
    start.X = doc.Pose(*e);
    start.omega = doc.Vector(*e, "omega", Vec3::Zero());
    start.v = doc.Vector(*e, "v", Vec3::Zero());
    start.explicit_pose =
        e->Attribute("xyz") || e->Attribute("rpy") || e->Attribute("omega") || e->Attribute("v");
    build->starts[b] = start;
  }
}

void FailFromSpec(const SceneDocument& doc, const SceneElement& e, const std::exception& ex) {
  const std::string text = ex.what();
  if (text.rfind(doc.source() + ":", 0) == 0) throw SceneError(text);
  doc.Fail(e, text);
}

void ReadParams(const SceneDocument& doc, const SceneElement& e, const char* owner,
                std::map<std::string, std::string>* attributes) {
  for (const SceneElement* param : Children(e, "param")) {
    doc.CheckAttributes(*param, {"name", "value"});
    doc.CheckChildren(*param, {});
    const std::string key = doc.String(*param, "name");
    if (!attributes->emplace(key, doc.String(*param, "value")).second) {
      doc.Fail(*param, fmt::format("duplicate name: the {} has this parameter already", owner));
    }
  }
}

void AddJoints(SceneBuild* build) {
  const SceneDocument& doc = build->doc;
  for (const SceneElement* e : Children(doc.root(), "joint")) {
    doc.CheckAttributes(*e, {"name", "type", "parent", "child", "axis"});
    doc.CheckChildren(*e, {"parent_frame", "child_frame", "limit", "param"});
    JointSpec spec;
    spec.name = doc.String(*e, "name");
    spec.type = doc.String(*e, "type");
    spec.source = doc.Line(*e);
    if (!build->registry.Contains(spec.type)) {
      std::string known;
      for (const std::string& t : build->registry.types()) known += (known.empty() ? "" : ", ") + t;
      doc.Fail(*e, fmt::format("unknown joint type '{}' (registered: {}; a plugin's types need "
                               "its <plugin>)",
                               spec.type, known));
    }
    if (build->builder.FindJoint(spec.name)) doc.Fail(*e, "duplicate name: a joint has it already");
    const bool has_parent = e->Attribute("parent") != nullptr;
    const bool has_child = e->Attribute("child") != nullptr;
    if (has_parent != has_child) {
      doc.Fail(*e, fmt::format("missing required attribute '{}' (a joint names both bodies, or "
                               "neither for a joint that finds its own, such as a coupling)",
                               has_parent ? "child" : "parent"));
    }
    Mat34 X_PF = Mat34::Identity(), X_CF = Mat34::Identity();
    for (const char* side : {"parent_frame", "child_frame"}) {
      const std::vector<const SceneElement*> frames = Children(*e, side);
      if (frames.size() > 1)
        doc.Fail(*frames[1], fmt::format("a <joint> has at most one <{}>", side));
      if (frames.empty()) continue;
      doc.CheckAttributes(*frames[0], {"xyz", "rpy"});
      doc.CheckChildren(*frames[0], {});
      (side[0] == 'p' ? X_PF : X_CF) = doc.Pose(*frames[0]);
    }
    if (has_parent) {
      // the joint frame is given in the named link's frame, which sits on its body at X_BF
      const SceneFrame parent = build->Frame(*e, "parent");
      const SceneFrame child = build->Frame(*e, "child");
      spec.bodies = {parent.body, child.body};
      spec.X_PJ = Compose(parent.X_BF, X_PF);
      spec.X_CJ = Compose(child.X_BF, X_CF);
    }
    const Vec3 axis = doc.Vector(*e, "axis", Vec3::UnitZ());
    if (!(axis.norm() > 0.0)) doc.Fail(*e, "attribute 'axis': the zero vector has no direction");
    spec.axis = axis.normalized();
    for (const SceneElement* limit : Children(*e, "limit")) {
      doc.CheckAttributes(*limit, {"lower", "upper", "effort", "velocity"});
      doc.CheckChildren(*limit, {});
      if (limit->Attribute("lower")) spec.lower = doc.Numbers(*limit, "lower");
      if (limit->Attribute("upper")) spec.upper = doc.Numbers(*limit, "upper");
      if (limit->Attribute("effort")) spec.effort_limit = doc.Numbers(*limit, "effort");
      if (limit->Attribute("velocity")) spec.velocity_limit = doc.Numbers(*limit, "velocity");
    }
    ReadParams(doc, *e, "joint", &spec.attributes);
    try {
      build->builder.AddJoint(build->registry.Create(spec, build->builder));
    } catch (const SceneError&) {
      throw;
    } catch (const std::exception& ex) {
      FailFromSpec(doc, *e, ex);
    }
  }
}

}  // namespace orthodyn::internal
