// <integrator>, <duration> and <output>: how the scene is meant to be run, checked against the
// built model.

#include <fmt/format.h>

#include <optional>
#include <string>
#include <vector>

#include "orthodyn/solvers/integrator.h"
#include "scene_build.h"

namespace orthodyn::internal {
namespace {

// The element of that tag, or null (CheckRoot in scene_loader.cc refuses a second one).
const SceneElement* Find(const SceneDocument& doc, const char* tag) {
  return doc.root().FirstChildElement(tag);
}

}  // namespace

void ReadIntegrator(const SceneDocument& doc, const SceneElement& e, SceneIntegrator* out) {
  doc.CheckAttributes(e, {"name", "h", "rtol", "atol", "h_min", "rho_infinity"});
  doc.CheckChildren(e, {});
  out->name = doc.String(e, "name");
  std::string known;
  bool found = false;
  for (const std::string& n : IntegratorNames()) {
    found = found || n == out->name;
    known += (known.empty() ? "" : ", ") + n;
  }
  if (!found) doc.Fail(e, fmt::format("unknown integrator '{}' (available: {})", out->name, known));
  out->h = doc.Number(e, "h", out->h);
  if (out->h <= 0.0) doc.Fail(e, fmt::format("attribute 'h' = {}: must be > 0", out->h));
  IntegratorOptions& o = out->options;
  o.rtol = doc.Number(e, "rtol", o.rtol);
  o.atol = doc.Number(e, "atol", o.atol);
  o.h_min = doc.Number(e, "h_min", o.h_min);
  for (const auto& [name, value] :
       {std::pair{"rtol", o.rtol}, std::pair{"atol", o.atol}, std::pair{"h_min", o.h_min}}) {
    if (value < 0.0) doc.Fail(e, fmt::format("attribute '{}' = {}: must be >= 0", name, value));
  }
  if (o.rtol > 0.0 && o.atol <= 0.0) {
    doc.Fail(e, "attribute 'atol': must be > 0 with rtol > 0 (coordinates that pass through 0)");
  }
  out->rho_infinity = doc.Number(e, "rho_infinity", out->rho_infinity);
  if (out->rho_infinity < 0.0 || out->rho_infinity > 1.0) {
    doc.Fail(e, fmt::format("attribute 'rho_infinity' = {}: must be in [0, 1]", out->rho_infinity));
  }
}

namespace {

void ReadOutput(const SceneDocument& doc, const SceneElement& e, const Model& model,
                SceneOutput* out) {
  doc.CheckAttributes(e, {"bodies", "joints", "multipliers"});
  doc.CheckChildren(e, {});
  for (const std::string& name : doc.Names(e, "bodies")) {
    const std::optional<BodyIndex> b = model.FindBody(name);
    if (!b) doc.Fail(e, fmt::format("attribute 'bodies': unknown body '{}'", name));
    out->bodies.push_back(*b);
  }
  for (const std::string& name : doc.Names(e, "joints")) {
    const std::optional<JointIndex> j = model.FindJoint(name);
    if (!j) doc.Fail(e, fmt::format("attribute 'joints': unknown joint '{}'", name));
    out->joints.push_back(*j);
  }
  for (const std::string& name : doc.Names(e, "multipliers")) {
    if (const std::optional<JointIndex> j = model.FindJoint(name)) {
      out->joint_multipliers.push_back(*j);
    } else if (const std::optional<BodyIndex> b = model.FindBody(name)) {
      out->body_multipliers.push_back(*b);
    } else {
      doc.Fail(e, fmt::format("attribute 'multipliers': '{}' is neither a joint nor a body", name));
    }
  }
}

}  // namespace

void ReadSettings(const SceneDocument& doc, Scene* scene) {
  if (const SceneElement* e = Find(doc, "integrator")) ReadIntegrator(doc, *e, &scene->integrator);
  if (const SceneElement* e = Find(doc, "duration")) {
    doc.CheckAttributes(*e, {"value"});
    doc.CheckChildren(*e, {});
    scene->duration = doc.Number(*e, "value");
    if (scene->duration <= 0.0) {
      doc.Fail(*e, fmt::format("attribute 'value' = {}: must be > 0", scene->duration));
    }
  }
  if (const SceneElement* e = Find(doc, "output")) {
    ReadOutput(doc, *e, scene->model, &scene->output);
  }
}

}  // namespace orthodyn::internal
