#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "orthodyn/core/joint_space.h"
#include "orthodyn/io/scene.h"
#include "orthodyn/solvers/workspace.h"

namespace orthodyn::cli {

/// The columns of `simulate SCENE --out`, from the scene's <output> (every body when it has none):
/// t; per body <b>.x <b>.y <b>.z (its frame origin, world) and <b>.R00 ... <b>.R22 (row-major);
/// per joint q.<j> and v.<j> (q.<j>.0, ... for a joint with several coordinates); per joint
/// multiplier mu.<j>.0 ... (one per constraint row: the joint's reaction, G_jᵀ μ_j on the
/// bodies); per body multiplier Lambda.<b>.00 01 02 11 12 22 (its orthonormality multiplier, the
/// body's internal stress; symmetric). Multipliers come from forward dynamics at the row's state.
std::vector<std::string> SceneColumns(const Scene& scene);

/// A CSV file with one row per call of WriteRow, every number as %.17g.
class SceneCsv {
 public:
  /// Creates (or truncates) `path` and writes the header.
  /// @throws BadInput naming the file if it cannot be opened, or naming the scene if an output
  ///   joint is not a tree joint (it has no coordinates).
  SceneCsv(const std::string& path, const Scene& scene);
  ~SceneCsv();
  SceneCsv(const SceneCsv&) = delete;
  SceneCsv& operator=(const SceneCsv&) = delete;

  /// Appends the state.
  /// @throws std::runtime_error naming the file if writing fails.
  void WriteRow(const State& state);
  /// @throws std::runtime_error naming the file if the data could not be written.
  void Close();

  std::int64_t rows() const { return rows_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  const Scene& scene_;
  std::vector<BodyIndex> bodies_;
  std::unique_ptr<JointSpace> space_;  // when joint coordinates are written
  std::unique_ptr<Workspace> ws_;      // when multipliers are written
  Eigen::VectorXd q_, v_;
  std::int64_t rows_ = 0;
  std::string line_;
};

}  // namespace orthodyn::cli
