#include "orthodyn/io/scene.h"

// The public entry points. Loading runs in stages (scene_build.h): the document, the plugins,
// the included URDFs, bodies, joints, force elements and gravity into one ModelBuilder; then the
// initial state and the settings on the built model. Any error throws before a Scene exists.

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <fstream>
#include <sstream>
#include <utility>

#include "orthodyn/core/error.h"
#include "orthodyn/io/scene_error.h"
#include "scene_build.h"
#include "scene_document.h"

namespace orthodyn {

Scene::Scene(Model built) : model(std::move(built)), state(model) {}

namespace {

std::string ReadSceneText(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw SceneError(fmt::format("{}: cannot be read: no such file", name));
  }
  if (std::filesystem::is_directory(status)) {
    throw SceneError(fmt::format("{}: cannot be read: it is a directory", name));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(fmt::format("{}: cannot be read: {}", name, std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void CheckRoot(const internal::SceneDocument& doc) {
  const internal::SceneElement& root = doc.root();
  doc.CheckAttributes(root, {"name"});
  doc.CheckChildren(root, {"plugin", "include", "gravity", "body", "joint", "joint_spring_damper",
                           "point_spring_damper", "effort", "force", "state", "integrator",
                           "duration", "output", "reference"});
  for (const char* tag : {"gravity", "state", "integrator", "duration", "output", "reference"}) {
    const std::vector<const internal::SceneElement*> all = internal::Children(root, tag);
    if (all.size() > 1) {
      doc.Fail(*all[1], fmt::format("<{}> appears twice (first at {})", tag, doc.Line(*all[0])));
    }
  }
}

}  // namespace

Scene LoadSceneString(const std::string& xml, JointRegistry& registry, std::string_view source,
                      const std::filesystem::path& base_directory) {
  const internal::SceneDocument doc(xml, std::string(source));
  CheckRoot(doc);
  internal::SceneBuild build(doc, base_directory, &registry);
  internal::LoadPlugins(&build);
  internal::AddIncludes(&build);
  internal::AddBodies(&build);
  internal::AddJoints(&build);
  internal::AddForceElements(&build);
  internal::SetGravity(&build);
  if (build.builder.num_bodies() == 0) {
    doc.Fail(doc.root(), "no body to simulate (no <body>, and no included URDF has one)");
  }
  std::optional<Scene> scene;
  try {
    scene.emplace(std::move(build.builder).Build());
  } catch (const std::exception& ex) {
    // what only the whole model can check (a force element on a joint it does not fit)
    doc.Fail(doc.root(), ex.what());
  }
  scene->name = doc.root().Attribute("name") ? doc.root().Attribute("name") : "";
  scene->source = doc.source();
  internal::SetInitialState(build, &*scene);
  internal::ReadSettings(doc, &*scene);
  internal::ReadReference(doc, &*scene);
  scene->urdfs = std::move(build.urdfs);
  scene->warnings = std::move(build.warnings);
  for (const std::string& w : scene->model.warnings()) {
    scene->warnings.push_back(fmt::format("{}: {}", doc.source(), w));
  }
  return std::move(*scene);
}

Scene LoadSceneFile(const std::filesystem::path& path, JointRegistry& registry) {
  return LoadSceneString(ReadSceneText(path), registry, path.string(), path.parent_path());
}

bool IsSceneFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.string().c_str()) != tinyxml2::XML_SUCCESS) return false;
  const tinyxml2::XMLElement* root = doc.RootElement();
  return root != nullptr && std::strcmp(root->Name(), "scene") == 0;
}

}  // namespace orthodyn
