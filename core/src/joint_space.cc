#include "orthodyn/core/joint_space.h"

#include <fmt/format.h>

#include "bound_joint_input.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"

namespace orthodyn {
using internal::BoundInput;
using internal::GatherBodies;
using internal::JointVector;
using internal::VelocityMap;

JointSpace::JointSpace(const Model& model, JointSpaceOptions options) : model_(&model) {
  const int nb = model.num_bodies();
  std::vector<int> tree_joint_of_body(static_cast<size_t>(nb), -1);
  q_offset_.assign(static_cast<size_t>(model.num_joints()), -1);
  v_offset_.assign(static_cast<size_t>(model.num_joints()), -1);
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    if (joint.num_bodies() != 2 || !joint.defines_relative_pose()) continue;
    const BodyIndex child = joint.bodies()[1];
    if (child == kWorld || tree_joint_of_body[static_cast<size_t>(child.value())] >= 0) continue;
    tree_joint_of_body[static_cast<size_t>(child.value())] = j;
    tree_joints_.push_back(JointIndex(j));
    q_offset_[static_cast<size_t>(j)] = nq_;
    v_offset_[static_cast<size_t>(j)] = nv_;
    nq_ += joint.num_positions();
    nv_ += joint.num_velocities();
  }
  // Parents first: a body is placed once its tree joint's parent is the world or placed.
  std::vector<int> state(static_cast<size_t>(nb), 0);  // 0 new, 1 on the path, 2 placed
  for (int b = 0; b < nb; ++b) {
    if (tree_joint_of_body[static_cast<size_t>(b)] >= 0) continue;
    if (options.allow_free_bodies) {
      free_bodies_.push_back(BodyIndex(b));
      state[static_cast<size_t>(b)] = 2;
    } else {
      throw ModelError(fmt::format(
          "JointSpace: body '{}' is not the child of any joint that places it (revolute, "
          "prismatic, universal, spherical, cylindrical, planar, weld, ...): the joint-space view "
          "needs a tree",
          model.body(BodyIndex(b)).name()));
    }
  }
  for (int start = 0; start < nb; ++start) {
    std::vector<int> path;
    int b = start;
    while (b >= 0 && state[static_cast<size_t>(b)] == 0) {
      state[static_cast<size_t>(b)] = 1;
      path.push_back(b);
      const BodyIndex parent =
          model.joint(JointIndex(tree_joint_of_body[static_cast<size_t>(b)])).bodies()[0];
      b = parent.value();
    }
    if (b >= 0 && state[static_cast<size_t>(b)] == 1) {
      std::string joints;
      bool in_cycle = false;
      for (int p : path) {
        in_cycle = in_cycle || p == b;
        if (!in_cycle) continue;
        const Joint& joint = model.joint(JointIndex(tree_joint_of_body[static_cast<size_t>(p)]));
        joints += (joints.empty() ? "'" : ", '") + joint.name() + "'";
      }
      throw ModelError(fmt::format(
          "JointSpace: joints {} form a cycle: no body on it is connected to the world", joints));
    }
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      state[static_cast<size_t>(*it)] = 2;
      placement_order_.push_back(JointIndex(tree_joint_of_body[static_cast<size_t>(*it)]));
    }
  }
}

void JointSpace::SetState(const Eigen::VectorXd& q, const Eigen::VectorXd& v, State* state) const {
  const Model& model = *model_;
  if (q.size() != nq_ || v.size() != nv_) {
    throw StateError(
        fmt::format("JointSpace::SetState(): expected q of size {} and v of size {}, "
                    "got {} and {}",
                    nq_, nv_, q.size(), v.size()));
  }
  if (!q.allFinite() || !v.allFinite()) {
    throw StateError("JointSpace::SetState(): q or v is not finite");
  }
  // q is the reference of the tree joints' angles, so reading them back gives q itself, turns and
  // all (the bodies alone fix an angle only modulo 2π).
  if (state->reference_positions.size() != model.num_joint_positions()) {
    state->reference_positions = Eigen::VectorXd::Zero(model.num_joint_positions());
  }
  for (const JointIndex j : tree_joints_) {
    const Joint& joint = model.joint(j);
    if (joint.num_positions() == 0) continue;
    state->reference_positions.segment(joint.position_slot(), joint.num_positions()) =
        q.segment(position_offset(j), joint.num_positions());
  }
  for (const JointIndex j : placement_order_) {
    const Joint& joint = model.joint(j);
    const JointSpec& spec = joint.spec();
    const BodyIndex parent = joint.bodies()[0], child = joint.bodies()[1];
    Mat3 R_P = Mat3::Identity();
    Vec3 a_P = Vec3::Zero(), w_P = Vec3::Zero(), adot_P = Vec3::Zero();
    if (parent != kWorld) {
      R_P = state->R(parent);
      a_P = state->a(parent);
      w_P = state->AngularVelocityWorld(parent);
      adot_P = state->Xdot(parent).col(3);
    }
    const auto qj = q.segment(position_offset(j), joint.num_positions());
    const auto vj = v.segment(velocity_offset(j), joint.num_velocities());
    Mat34 X_rel;
    joint.CalcRelativePose(qj, &X_rel);
    Vec3 w_rel, pdot_rel;
    joint.CalcRelativeVelocity(qj, vj, &w_rel, &pdot_rel);
    // Jp in the world, then Jc = Jp · X_rel, then the child frame from Jc = C · X_CJ.
    const Mat3 R_Jp = R_P * spec.X_PJ.leftCols<3>();
    const Vec3 o_Jp = R_P * spec.X_PJ.col(3) + a_P;
    const Vec3 odot_Jp = adot_P + w_P.cross(R_P * spec.X_PJ.col(3));
    const Mat3 R_Jc = R_Jp * X_rel.leftCols<3>();
    const Vec3 o_Jc = o_Jp + R_Jp * X_rel.col(3);
    const Vec3 w_C = w_P + R_Jp * w_rel;
    const Vec3 odot_Jc = odot_Jp + w_P.cross(R_Jp * X_rel.col(3)) + R_Jp * pdot_rel;
    const Mat3 R_C = R_Jc * spec.X_CJ.leftCols<3>().transpose();
    const Vec3 a_C = o_Jc - R_C * spec.X_CJ.col(3);
    const Vec3 adot_C = odot_Jc - w_C.cross(R_C * spec.X_CJ.col(3));
    state->X(child).leftCols<3>() = R_C;
    state->X(child).col(3) = a_C;
    state->Xdot(child).leftCols<3>() = Skew(w_C) * R_C;
    state->Xdot(child).col(3) = adot_C;
  }
  // Joints that close loops read their positions from the placed bodies.
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    if (joint.num_positions() == 0 || position_offset(JointIndex(j)) >= 0) continue;
    const BoundInput bound(joint, *state);
    JointVector q_loop(joint.num_positions());
    joint.CalcPositions(bound.in, q_loop);
    state->reference_positions.segment(joint.position_slot(), joint.num_positions()) = q_loop;
  }
}

void JointSpace::GetPositions(const State& state, Eigen::VectorXd* q) const {
  q->resize(nq_);
  for (const JointIndex j : tree_joints_) {
    const Joint& joint = model_->joint(j);
    const BoundInput bound(joint, state);
    joint.CalcPositions(bound.in, q->segment(position_offset(j), joint.num_positions()));
  }
}

void JointSpace::GetVelocities(const State& state, Eigen::VectorXd* v) const {
  v->resize(nv_);
  for (const JointIndex j : tree_joints_) {
    const Joint& joint = model_->joint(j);
    const BoundInput bound(joint, state);
    VelocityMap V(joint.num_velocities(), kBodyCoords * joint.num_bodies());
    joint.CalcVelocityMap(bound.in, V);
    v->segment(velocity_offset(j), joint.num_velocities()) = V * GatherBodies(joint, state.xdot);
  }
}

void JointSpace::GetVelocityDerivatives(const State& state, const Eigen::VectorXd& xddot,
                                        Eigen::VectorXd* vdot) const {
  vdot->resize(nv_);
  for (const JointIndex j : tree_joints_) {
    const Joint& joint = model_->joint(j);
    const BoundInput bound(joint, state);
    VelocityMap V(joint.num_velocities(), kBodyCoords * joint.num_bodies());
    joint.CalcVelocityMap(bound.in, V);
    JointVector bias(joint.num_velocities());
    joint.CalcVelocityMapBias(bound.in, bias);
    vdot->segment(velocity_offset(j), joint.num_velocities()) =
        V * GatherBodies(joint, xddot) + bias;
  }
}

void JointSpace::AddEffort(const State& state, const Eigen::VectorXd& tau,
                           Eigen::Ref<Eigen::VectorXd> f) const {
  ORTHODYN_DEMAND(tau.size() == nv_);
  for (const JointIndex j : tree_joints_) {
    const Joint& joint = model_->joint(j);
    if (joint.num_velocities() == 0) continue;
    const BoundInput bound(joint, state);
    VelocityMap V(joint.num_velocities(), kBodyCoords * joint.num_bodies());
    joint.CalcVelocityMap(bound.in, V);
    internal::ScatterEffort(joint, V, tau.segment(velocity_offset(j), joint.num_velocities()), f);
  }
}

}  // namespace orthodyn
