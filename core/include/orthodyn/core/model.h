#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "orthodyn/core/body.h"
#include "orthodyn/core/compliant_rows.h"
#include "orthodyn/core/force_element.h"
#include "orthodyn/core/joint.h"
#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

/// The mechanism: bodies, joints, force elements. Immutable once built; one Model may be shared by
/// any number of Workspaces and threads. Build it with ModelBuilder.
class ORTHODYN_EXPORT Model {
 public:
  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;
  ~Model();

  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  int num_joints() const { return static_cast<int>(joints_.size()); }
  /// 12 · num_bodies(): x = (r1, r2, r3, a) per body.
  int num_coordinates() const { return kBodyCoords * num_bodies(); }
  /// Σ joint rows (the orthonormality rows, 6 per body, come on top).
  int num_joint_rows() const { return num_joint_rows_; }
  /// Σ num_positions() over all joints: the size of State::reference_positions. Joint j's
  /// positions start at joint(j).position_slot().
  int num_joint_positions() const { return num_joint_positions_; }
  /// @throws std::out_of_range naming the index and the number of bodies (kWorld is no body).
  const Body& body(BodyIndex b) const {
    // One compare, negative indices included: cheap enough for the stepping loop.
    if (static_cast<size_t>(b.value()) >= bodies_.size()) ThrowBodyIndexOutOfRange(b.value());
    return bodies_[static_cast<size_t>(b.value())];
  }
  /// @throws std::out_of_range naming the index and the number of joints.
  const Joint& joint(JointIndex j) const {
    if (static_cast<size_t>(j.value()) >= joints_.size()) ThrowJointIndexOutOfRange(j.value());
    return *joints_[static_cast<size_t>(j.value())];
  }
  /// First row of joint j among the joint rows.
  int joint_row_offset(JointIndex j) const { return row_offsets_[static_cast<size_t>(j.value())]; }
  const std::vector<std::unique_ptr<ForceElement>>& force_elements() const { return forces_; }
  /// @name Compliant rows
  /// Force elements on ForcePath::kCompliant become row groups of the saddle-point system after
  /// the joints (DESIGN §4). Row group g < num_joints() is joint g; group num_joints() + i is
  /// compliant group i, whose rows follow all joint rows. Solvers that take compliant rows (a
  /// Workspace with WorkspaceOptions::compliant_rows) see every group; forward dynamics sees the
  /// joints and evaluates those elements' forces explicitly, which is exact at one instant.
  ///@{
  int num_compliant_groups() const { return static_cast<int>(compliant_.size()); }
  int num_compliant_rows() const { return num_compliant_rows_; }
  const CompliantRows& compliant_group(int i) const { return *compliant_[static_cast<size_t>(i)]; }
  const Joint& row_group(int g) const {
    return g < num_joints() ? joint(JointIndex(g)) : compliant_group(g - num_joints());
  }
  /// First row of group g: joint_row_offset for a joint, num_joint_rows() + ... for the rest.
  int row_group_offset(int g) const {
    return g < num_joints() ? row_offsets_[static_cast<size_t>(g)]
                            : compliant_offsets_[static_cast<size_t>(g - num_joints())];
  }
  /// "joint 'elbow'" or "force element 'damper'", for messages about a row group's rows.
  std::string RowGroupLabel(int g) const;
  /// True when force_elements()[i] takes the compliant path.
  bool is_compliant_element(size_t i) const { return compliant_element_[i]; }
  ///@}
  /// World gravity; zero when the model has none.
  const Vec3& gravity() const { return gravity_; }
  std::optional<BodyIndex> FindBody(std::string_view name) const;
  std::optional<JointIndex> FindJoint(std::string_view name) const;
  /// Non-fatal findings of the build, one sentence each (bodies with indefinite or singular N,
  /// ...).
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// "body 'x'" or "world", for messages.
  std::string BodyLabel(BodyIndex b) const;

 private:
  friend class ModelBuilder;
  Model();
  [[noreturn]] void ThrowBodyIndexOutOfRange(int b) const;
  [[noreturn]] void ThrowJointIndexOutOfRange(int j) const;

  std::vector<Body> bodies_;
  std::vector<std::unique_ptr<Joint>> joints_;
  std::vector<int> row_offsets_;
  int num_joint_rows_ = 0;
  int num_joint_positions_ = 0;
  std::vector<std::unique_ptr<ForceElement>> forces_;
  std::vector<std::unique_ptr<CompliantRows>> compliant_;
  std::vector<int> compliant_offsets_;
  std::vector<bool> compliant_element_;  // per force element
  int num_compliant_rows_ = 0;
  Vec3 gravity_ = Vec3::Zero();
  std::vector<std::string> warnings_;
  // name → index, so that building a model of n bodies costs O(n), not O(n²) name comparisons
  std::unordered_map<std::string, int> body_by_name_, joint_by_name_;
};

/// Collects bodies, joints and force elements, checks them, and builds an immutable Model.
///
/// @code
///   ModelBuilder builder;
///   BodyIndex top = builder.AddBody(Body("top", 1.0, Vec3::Zero(), J));
///   builder.AddJoint(std::make_unique<SphericalJoint>(spec));
///   builder.SetGravity(Vec3(0, 0, -9.81));
///   Model model = std::move(builder).Build();
/// @endcode
class ORTHODYN_EXPORT ModelBuilder {
 public:
  ModelBuilder();
  ~ModelBuilder();

  /// @throws ModelError if a body of that name exists already.
  BodyIndex AddBody(Body body);
  /// @throws ModelError naming the joint for an unknown body, a body twice, or a duplicate name.
  JointIndex AddJoint(std::unique_ptr<Joint> joint);
  void AddForceElement(std::unique_ptr<ForceElement> element);
  /// Adds a Gravity element unless g is zero (then no gravity pass runs at all).
  /// @throws ModelError if g is not finite.
  void SetGravity(const Vec3& g);
  /// @name What a joint factory may look up while the model is being built
  ///@{
  std::optional<BodyIndex> FindBody(std::string_view name) const;
  std::optional<JointIndex> FindJoint(std::string_view name) const;
  int num_bodies() const;
  int num_joints() const;
  /// @throws std::out_of_range for an index not added so far.
  const Body& body(BodyIndex b) const;
  const Joint& joint(JointIndex j) const;
  ///@}

  /// @throws ModelError for an empty model.
  Model Build() &&;

 private:
  std::unique_ptr<Model> model_;
};

}  // namespace orthodyn
