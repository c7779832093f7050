#include "scene_csv.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <iterator>
#include <stdexcept>

#include "exit_status.h"
#include "orthodyn/solvers/forward_dynamics.h"

namespace orthodyn::cli {
namespace {

void Append(std::string* line, double x) {
  line->push_back(',');
  fmt::format_to(std::back_inserter(*line), "{:.17g}", x);
}

std::vector<BodyIndex> OutputBodies(const Scene& scene) {
  const SceneOutput& o = scene.output;
  if (!o.bodies.empty() || !o.joints.empty() || !o.joint_multipliers.empty() ||
      !o.body_multipliers.empty()) {
    return o.bodies;
  }
  std::vector<BodyIndex> all;
  for (int b = 0; b < scene.model.num_bodies(); ++b) all.push_back(BodyIndex(b));
  return all;
}

// A joint's coordinate names: its name, or name.0, name.1, ... for several.
void AddNames(const std::string& prefix, const std::string& name, int n,
              std::vector<std::string>* columns) {
  if (n == 1) {
    columns->push_back(prefix + name);
    return;
  }
  for (int k = 0; k < n; ++k) columns->push_back(fmt::format("{}{}.{}", prefix, name, k));
}

}  // namespace

std::vector<std::string> SceneColumns(const Scene& scene) {
  const Model& model = scene.model;
  std::vector<std::string> columns = {"t"};
  for (const BodyIndex b : OutputBodies(scene)) {
    const std::string& n = model.body(b).name();
    for (const char* c : {"x", "y", "z"}) columns.push_back(fmt::format("{}.{}", n, c));
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) columns.push_back(fmt::format("{}.R{}{}", n, r, c));
    }
  }
  for (const JointIndex j : scene.output.joints) {
    AddNames("q.", model.joint(j).name(), model.joint(j).num_positions(), &columns);
  }
  for (const JointIndex j : scene.output.joints) {
    AddNames("v.", model.joint(j).name(), model.joint(j).num_velocities(), &columns);
  }
  for (const JointIndex j : scene.output.joint_multipliers) {
    for (int k = 0; k < model.joint(j).num_rows(); ++k) {
      columns.push_back(fmt::format("mu.{}.{}", model.joint(j).name(), k));
    }
  }
  for (const BodyIndex b : scene.output.body_multipliers) {
    for (const char* ij : {"00", "01", "02", "11", "12", "22"}) {
      columns.push_back(fmt::format("Lambda.{}.{}", model.body(b).name(), ij));
    }
  }
  return columns;
}

SceneCsv::SceneCsv(const std::string& path, const Scene& scene)
    : path_(path), scene_(scene), bodies_(OutputBodies(scene)) {
  if (!scene.output.joints.empty()) {
    space_ = std::make_unique<JointSpace>(scene.model, JointSpaceOptions{true});
    for (const JointIndex j : scene.output.joints) {
      if (space_->position_offset(j) < 0) {
        throw BadInput(
            fmt::format("{}: <output joints>: joint '{}' is not a tree joint, so it has "
                        "no coordinates to write",
                        scene.source, scene.model.joint(j).name()));
      }
    }
  }
  if (!scene.output.joint_multipliers.empty() || !scene.output.body_multipliers.empty()) {
    WorkspaceOptions options;
    options.compute_lambda = true;
    ws_ = std::make_unique<Workspace>(scene.model, options);
  }
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw BadInput(fmt::format("{}: cannot open for writing: {}", path, std::strerror(errno)));
  }
  const std::vector<std::string> columns = SceneColumns(scene);
  for (size_t k = 0; k < columns.size(); ++k) line_ += (k > 0 ? "," : "") + columns[k];
  line_ += '\n';
  if (std::fputs(line_.c_str(), file_) == EOF) {
    std::fclose(file_);
    file_ = nullptr;
    throw std::runtime_error(fmt::format("{}: write failed: {}", path_, std::strerror(errno)));
  }
}

SceneCsv::~SceneCsv() {
  if (file_ != nullptr) std::fclose(file_);
}

void SceneCsv::WriteRow(const State& state) {
  const Model& model = scene_.model;
  line_.clear();
  fmt::format_to(std::back_inserter(line_), "{:.17g}", state.t);
  for (const BodyIndex b : bodies_) {
    const Vec3 a = state.a(b);
    const Mat3 R = state.R(b);
    for (int i = 0; i < 3; ++i) Append(&line_, a(i));
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) Append(&line_, R(r, c));
    }
  }
  if (space_) {
    space_->GetPositions(state, &q_);
    space_->GetVelocities(state, &v_);
    for (const JointIndex j : scene_.output.joints) {
      for (int k = 0; k < model.joint(j).num_positions(); ++k) {
        Append(&line_, q_(space_->position_offset(j) + k));
      }
    }
    for (const JointIndex j : scene_.output.joints) {
      for (int k = 0; k < model.joint(j).num_velocities(); ++k) {
        Append(&line_, v_(space_->velocity_offset(j) + k));
      }
    }
  }
  if (ws_) {
    CalcForwardDynamics(model, state, ws_.get());
    for (const JointIndex j : scene_.output.joint_multipliers) {
      for (int k = 0; k < model.joint(j).num_rows(); ++k) {
        Append(&line_, ws_->mu(model.joint_row_offset(j) + k));
      }
    }
    for (const BodyIndex b : scene_.output.body_multipliers) {
      const Mat3& L = ws_->Lambda[static_cast<size_t>(b.value())];
      for (const auto& [r, c] : {std::pair{0, 0}, std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 1},
                                 std::pair{1, 2}, std::pair{2, 2}}) {
        Append(&line_, L(r, c));
      }
    }
  }
  line_ += '\n';
  if (std::fputs(line_.c_str(), file_) == EOF) {
    throw std::runtime_error(fmt::format("{}: write failed: {}", path_, std::strerror(errno)));
  }
  ++rows_;
}

void SceneCsv::Close() {
  if (file_ == nullptr) return;
  const bool failed = std::fflush(file_) != 0 || std::ferror(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || close_failed) {
    throw std::runtime_error(fmt::format("{}: write failed: {}", path_, std::strerror(errno)));
  }
}

}  // namespace orthodyn::cli
