#include "orthodyn/io/urdf_loader.h"

// Loading runs in three stages, one file each: the document (urdf_document.h: XML checks, cycles,
// lines, urdfdom's parse), the tree (urdf_tree.h: checks, merging fixed joints, dropping massless
// leaves, the floating base) and the conversion (urdf_conversion.h: bodies, joint specs, dampers,
// mimic couplings). This file holds the public entry points.

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include "orthodyn/core/error.h"
#include "orthodyn/io/urdf_error.h"
#include "urdf_conversion.h"
#include "urdf_document.h"
#include "urdf_pose.h"
#include "urdf_tree.h"

namespace orthodyn {

UrdfModel::UrdfModel(Model built, UrdfInfo info)
    : UrdfInfo(std::move(info)), model(std::move(built)) {}

const UrdfFrame* UrdfInfo::FindFrame(std::string_view link) const {
  for (const UrdfFrame& f : frames) {
    if (f.name == link) return &f;
  }
  return nullptr;
}

namespace {

std::string ReadFile(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw UrdfError(fmt::format("{}: cannot be read: no such file", name));
  }
  if (std::filesystem::is_directory(status)) {
    throw UrdfError(fmt::format("{}: cannot be read: it is a directory", name));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw UrdfError(fmt::format("{}: cannot be read: {}", name, std::strerror(errno)));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw UrdfError(fmt::format("{}: cannot be read: {}", name, std::strerror(errno)));
  return text.str();
}

// Twice the longest sequence a UTF-8 lead byte announces (4): room for a step that starts on the
// text's last byte, and one more from where it lands.
constexpr size_t kUtf8MaxSequence = 8;

}  // namespace

UrdfInfo AddUrdfString(const std::string& xml, const JointRegistry& registry,
                       const UrdfOptions& options, std::string_view source_name,
                       ModelBuilder* builder) {
  ORTHODYN_DEMAND(builder != nullptr);
  const std::string source(source_name);
  UrdfInfo info;
  info.source = source;
  // TinyXML 2.6.2 (under both our document and urdfdom) steps over a UTF-8 sequence by the
  // length its lead byte announces, without looking for the terminating NUL: a lead byte at the
  // end of the text makes it read past the string. NULs after the text keep every such step
  // inside the buffer, where the parser then sees the end.
  const std::string padded = xml + std::string(kUtf8MaxSequence, '\0');
  // the three stages: the text, the tree, the model
  const internal::UrdfDocument doc(padded, source);
  const urdf::ModelInterfaceSharedPtr urdf =
      internal::ParseWithUrdfdom(padded, doc, &info.warnings);
  const internal::UnlinkOnExit unlink{urdf.get()};
  info.robot_name = urdf->getName();
  internal::UrdfTree tree = internal::BuildUrdfTree(*urdf, doc, options, &info);
  // The world group's link frames are the world's; a posed fixed base moves all of them.
  for (internal::TreeLink& link : tree.links) {
    if (link.group < 0) continue;
    if (tree.groups[static_cast<size_t>(link.group)].kind != internal::TreeGroup::Kind::kWorld) {
      continue;
    }
    link.X_GL = internal::Compose(options.root_pose, link.X_GL);
  }
  internal::AddUrdfTree(&tree, doc, registry, options.damping, &info, builder);
  return info;
}

UrdfInfo AddUrdfFile(const std::filesystem::path& path, const JointRegistry& registry,
                     const UrdfOptions& options, ModelBuilder* builder) {
  return AddUrdfString(ReadFile(path), registry, options, path.string(), builder);
}

UrdfModel LoadUrdfString(const std::string& xml, const JointRegistry& registry,
                         const UrdfOptions& options, std::string_view source_name) {
  ModelBuilder builder;
  UrdfInfo info = AddUrdfString(xml, registry, options, source_name, &builder);
  try {
    builder.SetGravity(options.gravity);
  } catch (const ModelError& e) {
    throw UrdfError(fmt::format("{}: UrdfOptions: {}", info.source, e.what()));
  }
  if (builder.num_bodies() == 0) {
    throw UrdfError(fmt::format(
        "{}: robot '{}': no body is left to simulate (every link is part of the world or "
        "massless)",
        info.source, info.robot_name));
  }
  return UrdfModel(std::move(builder).Build(), std::move(info));
}

UrdfModel LoadUrdfFile(const std::filesystem::path& path, const JointRegistry& registry,
                       const UrdfOptions& options) {
  return LoadUrdfString(ReadFile(path), registry, options, path.string());
}

}  // namespace orthodyn
