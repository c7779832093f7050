#pragma once

#include <Eigen/Core>
#include <vector>

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

class Joint;
class Model;
struct State;

/// The joint-space view of a model whose bodies form a tree: every body is the child of exactly
/// one *tree joint* (a two-body joint that defines a relative pose: revolute, prismatic, universal,
/// spherical, ..., weld), and the tree joints reach the world without a cycle. Every other joint
/// (a distance rod, a second joint on the same pair, a coupling) closes a loop and stays a
/// constraint.
///
/// Joint positions q and velocities v are stacked in the order of the tree joints as they appear in
/// the model, each with the joint's own convention (core/joint.h). From (q, v) the view places
/// every body so that all tree joints hold to round-off; from a state it reads (q, v) and, from ẍ,
/// v̇.
///
/// Free bodies. A body that no tree joint places (a floating base, a thrown object) makes the
/// constructor throw unless `allow_free_bodies` is set; then it is a root placed by the caller
/// (State::SetBody) before SetState, which places the bodies below it relative to it. Its pose and
/// velocity are not part of q and v.
///
/// @code
///   JointSpace space(model);
///   State s(model);
///   space.SetState(q, v, &s);
///   space.GetVelocityDerivatives(s, ws.xddot, &vdot);
/// @endcode
struct JointSpaceOptions {
  bool allow_free_bodies = false;
};

class JointSpace;

/// The tree joints' velocity maps V_j = ∂v_j/∂ẋ at one configuration x, for a caller that needs
/// them more than once there: forward dynamics maps the efforts through Vᵀ before the solve and
/// the accelerations through V after it. JointSpace::CalcVelocityMaps fills it; the AddEffort and
/// GetVelocityDerivatives overloads that take it read it instead of evaluating the joints again.
///
/// Caller-owned scratch (the JointSpace and the Model stay read-only and shareable): one per
/// thread. It does not watch the state: after x changes, call CalcVelocityMaps again before using
/// it (the maps depend on x only, not on ẋ or t).
class ORTHODYN_EXPORT JointVelocityMaps {
 public:
  JointVelocityMaps() = default;
  /// Sized for `space`, so that CalcVelocityMaps allocates nothing.
  explicit JointVelocityMaps(const JointSpace& space);

 private:
  friend class JointSpace;
  const JointSpace* space_ = nullptr;  // the JointSpace that filled it, or null
  // Tree joint j's nv_j × 24 map, column-major, at 24 · velocity_offset(j).
  Eigen::VectorXd values_;
};

class ORTHODYN_EXPORT JointSpace {
 public:
  /// @throws ModelError naming the body that no tree joint places (unless free bodies are allowed),
  ///   or the joints of a cycle.
  explicit JointSpace(const Model& model, JointSpaceOptions options = {});

  int num_positions() const { return nq_; }
  int num_velocities() const { return nv_; }
  /// Tree joints in model order, and the order in which they are placed (parents first).
  const std::vector<JointIndex>& tree_joints() const { return tree_joints_; }
  const std::vector<JointIndex>& placement_order() const { return placement_order_; }
  /// Bodies without a tree joint, in body order (empty unless allowed).
  const std::vector<BodyIndex>& free_bodies() const { return free_bodies_; }
  /// Offsets of a joint's coordinates in q and v; −1 for a joint that is not a tree joint.
  int position_offset(JointIndex j) const { return q_offset_[static_cast<size_t>(j.value())]; }
  int velocity_offset(JointIndex j) const { return v_offset_[static_cast<size_t>(j.value())]; }

  /// Places every body with a tree joint from (q, v) and the free bodies' poses in `state`;
  /// state->t is kept.
  /// @throws StateError if q or v has the wrong size or is not finite.
  void SetState(const Eigen::VectorXd& q, const Eigen::VectorXd& v, State* state) const;
  void GetPositions(const State& state, Eigen::VectorXd* q) const;
  void GetVelocities(const State& state, Eigen::VectorXd* v) const;
  /// v̇ = V ẍ + V̇ ẋ for accelerations ẍ (12 per body) at the state.
  void GetVelocityDerivatives(const State& state, const Eigen::VectorXd& xddot,
                              Eigen::VectorXd* vdot) const;
  /// f += Vᵀ τ: the generalized forces of joint efforts τ (one per joint velocity).
  void AddEffort(const State& state, const Eigen::VectorXd& tau,
                 Eigen::Ref<Eigen::VectorXd> f) const;

  /// @name At a configuration whose velocity maps are already computed
  /// The same results as the overloads above, with V read from `maps`, which must come from
  /// CalcVelocityMaps of this JointSpace at the state's current x (the overloads that read maps
  /// throw std::invalid_argument for maps this JointSpace did not compute).
  ///@{
  /// Every tree joint's V at state.x into *maps (sized on the first call, or by the
  /// JointVelocityMaps(space) constructor).
  void CalcVelocityMaps(const State& state, JointVelocityMaps* maps) const;
  void GetVelocityDerivatives(const State& state, const JointVelocityMaps& maps,
                              const Eigen::VectorXd& xddot, Eigen::VectorXd* vdot) const;
  void AddEffort(const JointVelocityMaps& maps, const Eigen::VectorXd& tau,
                 Eigen::Ref<Eigen::VectorXd> f) const;
  ///@}

 private:
  // What the per-call loops read of a tree joint, fixed at construction (Model is immutable), so
  // that they make no virtual calls for sizes and no index look-ups.
  struct TreeJoint {
    const Joint* joint = nullptr;
    BodyIndex parent, child;
    int q_offset = 0, v_offset = 0;  // in q and v
    int nq = 0, nv = 0;
    int position_slot = -1;  // in State::reference_positions
  };

  const Model* model_;
  int nq_ = 0, nv_ = 0;
  std::vector<JointIndex> tree_joints_, placement_order_;
  std::vector<BodyIndex> free_bodies_;
  std::vector<int> q_offset_, v_offset_;
  std::vector<TreeJoint> placement_;                    // in placement order
  std::vector<JointIndex> loop_joints_with_positions_;  // non-tree joints with nq > 0
};

}  // namespace orthodyn
