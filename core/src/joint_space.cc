#include "orthodyn/core/joint_space.h"

#include <fmt/format.h>

#include <stdexcept>

#include "bound_joint_input.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/core/world.h"

namespace orthodyn {
using internal::BoundInput;
using internal::JointVector;
using internal::VelocityMap;

namespace {

constexpr int kPairCoords = 2 * kBodyCoords;  // a tree joint's two bodies

// A tree joint's JointInput pointing into a state: BoundInput for exactly the two bodies, whose
// indices the JointSpace already holds. Built in place (in.x points into it).
struct PairInput {
  const double* x[2];
  const double* xdot[2];
  JointInput in;
  PairInput(BodyIndex parent, BodyIndex child, const State& state) {
    x[0] = parent == kWorld ? kWorldCoordinates : state.x.data() + kBodyCoords * parent.value();
    xdot[0] = parent == kWorld ? kWorldVelocity : state.xdot.data() + kBodyCoords * parent.value();
    x[1] = state.x.data() + kBodyCoords * child.value();
    xdot[1] = state.xdot.data() + kBodyCoords * child.value();
    in.t = state.t;
    in.x = x;
    in.xdot = xdot;
    in.reference_positions =
        state.reference_positions.size() != 0 ? state.reference_positions.data() : nullptr;
  }
  PairInput(const PairInput&) = delete;
  PairInput& operator=(const PairInput&) = delete;
};

// A tree joint's map V is column-major nv × 24 (outer stride nv): the parent's 12 columns, then
// the child's. A one-velocity joint's (most of them) is one contiguous row, read as fixed-size
// 12-vectors; the world parent's block is skipped.
using Vec12 = Eigen::Matrix<double, kBodyCoords, 1>;

Eigen::Map<const Vec12> BodyBlock(const Eigen::VectorXd& all, BodyIndex b) {
  return Eigen::Map<const Vec12>(all.data() + kBodyCoords * b.value());
}

// out += V y for a stacked y (12 per body).
void AddPairMap(const double* V, int nv, BodyIndex parent, BodyIndex child,
                const Eigen::VectorXd& y, Eigen::Ref<Eigen::VectorXd> out) {
  if (nv == 1) {
    double sum = Eigen::Map<const Vec12>(V + kBodyCoords).dot(BodyBlock(y, child));
    if (parent != kWorld) sum += Eigen::Map<const Vec12>(V).dot(BodyBlock(y, parent));
    out(0) += sum;
    return;
  }
  const Eigen::Map<const Eigen::MatrixXd> M(V, nv, kPairCoords);
  out.noalias() += M.rightCols<kBodyCoords>() * BodyBlock(y, child);
  if (parent != kWorld) out.noalias() += M.leftCols<kBodyCoords>() * BodyBlock(y, parent);
}

// f += Vᵀ τ on the pair's moving bodies.
void ScatterPair(const double* V, int nv, BodyIndex parent, BodyIndex child,
                 const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::Ref<Eigen::VectorXd> f) {
  auto f_child = f.segment<kBodyCoords>(kBodyCoords * child.value());
  if (nv == 1) {
    f_child += tau(0) * Eigen::Map<const Vec12>(V + kBodyCoords);
    if (parent != kWorld) {
      f.segment<kBodyCoords>(kBodyCoords * parent.value()) += tau(0) * Eigen::Map<const Vec12>(V);
    }
    return;
  }
  const Eigen::Map<const Eigen::MatrixXd> M(V, nv, kPairCoords);
  f_child.noalias() += M.rightCols<kBodyCoords>().transpose() * tau;
  if (parent != kWorld) {
    f.segment<kBodyCoords>(kBodyCoords * parent.value()).noalias() +=
        M.leftCols<kBodyCoords>().transpose() * tau;
  }
}

void CheckMaps(bool ours, const char* method) {
  if (!ours) {
    throw std::invalid_argument(
        fmt::format("JointSpace::{}(): the velocity maps were not computed by this JointSpace; "
                    "call CalcVelocityMaps(state, &maps) on it first",
                    method));
  }
}

}  // namespace

JointVelocityMaps::JointVelocityMaps(const JointSpace& space)
    : values_(Eigen::VectorXd::Zero(kPairCoords * space.num_velocities())) {}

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
  for (const JointIndex j : placement_order_) {
    const Joint& joint = model.joint(j);
    placement_.push_back({&joint, joint.bodies()[0], joint.bodies()[1], position_offset(j),
                          velocity_offset(j), joint.num_positions(), joint.num_velocities(),
                          joint.position_slot()});
  }
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    if (joint.num_positions() > 0 && position_offset(JointIndex(j)) < 0) {
      loop_joints_with_positions_.push_back(JointIndex(j));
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
  for (const TreeJoint& tj : placement_) {
    for (int i = 0; i < tj.nq; ++i) {
      state->reference_positions(tj.position_slot + i) = q(tj.q_offset + i);
    }
  }
  for (const TreeJoint& tj : placement_) {
    const JointSpec& spec = tj.joint->spec();
    const auto R_PJ = spec.X_PJ.leftCols<3>();
    const auto p_PJ = spec.X_PJ.col(3);
    // Jp in the world and its motion, with arm = o_Jp − a_P; the world parent is X = [I | 0],
    // Ẋ = 0.
    Mat3 R_Jp = R_PJ;
    Vec3 arm = p_PJ, a_P = Vec3::Zero(), adot_P = Vec3::Zero(), w_P = Vec3::Zero();
    if (tj.parent != kWorld) {
      const auto X_P = state->X(tj.parent);
      const auto Xdot_P = state->Xdot(tj.parent);
      // ω = vee(skew(Ṙ Rᵀ)) = ½ Σₖ rₖ × ṙₖ, which equals State::AngularVelocityWorld wherever R is
      // orthonormal.
      w_P = 0.5 * (X_P.col(0).cross(Xdot_P.col(0)) + X_P.col(1).cross(Xdot_P.col(1)) +
                   X_P.col(2).cross(Xdot_P.col(2)));
      R_Jp.noalias() = X_P.leftCols<3>() * R_PJ;
      arm.noalias() = X_P.leftCols<3>() * p_PJ;
      a_P = X_P.col(3);
      adot_P = Xdot_P.col(3);
    }
    const auto qj = q.segment(tj.q_offset, tj.nq);
    Mat34 X_rel;
    tj.joint->DoCalcRelativePose(qj, &X_rel);
    Vec3 w_rel, pdot_rel;
    tj.joint->DoCalcRelativeVelocity(qj, v.segment(tj.v_offset, tj.nv), &w_rel, &pdot_rel);
    // Jc = Jp · X_rel (arm_Jc = o_Jc − a_P), then the child frame from Jc = C · X_CJ.
    const Mat3 R_Jc = R_Jp * X_rel.leftCols<3>();
    const Vec3 arm_Jc = arm + R_Jp * X_rel.col(3);
    const Vec3 w_C = w_P + R_Jp * w_rel;
    const Vec3 odot_Jc = adot_P + w_P.cross(arm_Jc) + R_Jp * pdot_rel;
    auto X_C = state->X(tj.child);
    auto Xdot_C = state->Xdot(tj.child);
    X_C.leftCols<3>().noalias() = R_Jc * spec.X_CJ.leftCols<3>().transpose();
    const Vec3 arm_C = X_C.leftCols<3>() * spec.X_CJ.col(3);
    X_C.col(3) = a_P + arm_Jc - arm_C;
    for (int k = 0; k < 3; ++k) Xdot_C.col(k) = w_C.cross(X_C.col(k));  // Ṙ = j(ω) R
    Xdot_C.col(3) = odot_Jc - w_C.cross(arm_C);
  }
  // Joints that close loops read their positions from the placed bodies.
  for (const JointIndex j : loop_joints_with_positions_) {
    const Joint& joint = model.joint(j);
    const BoundInput bound(joint, *state);
    JointVector q_loop(joint.num_positions());
    joint.CalcPositions(bound.in, q_loop);
    state->reference_positions.segment(joint.position_slot(), joint.num_positions()) = q_loop;
  }
}

void JointSpace::GetPositions(const State& state, Eigen::VectorXd* q) const {
  q->resize(nq_);
  for (const TreeJoint& tj : placement_) {
    const PairInput pair(tj.parent, tj.child, state);
    tj.joint->CalcPositions(pair.in, q->segment(tj.q_offset, tj.nq));
  }
}

void JointSpace::GetVelocities(const State& state, Eigen::VectorXd* v) const {
  v->resize(nv_);
  for (const TreeJoint& tj : placement_) {
    if (tj.nv == 0) continue;
    const PairInput pair(tj.parent, tj.child, state);
    VelocityMap V(tj.nv, kPairCoords);
    tj.joint->DoCalcVelocityMap(pair.in, V);
    auto v_j = v->segment(tj.v_offset, tj.nv);
    v_j.setZero();
    AddPairMap(V.data(), tj.nv, tj.parent, tj.child, state.xdot, v_j);
  }
}

void JointSpace::GetVelocityDerivatives(const State& state, const Eigen::VectorXd& xddot,
                                        Eigen::VectorXd* vdot) const {
  vdot->resize(nv_);
  for (const TreeJoint& tj : placement_) {
    if (tj.nv == 0) continue;
    const PairInput pair(tj.parent, tj.child, state);
    VelocityMap V(tj.nv, kPairCoords);
    tj.joint->DoCalcVelocityMap(pair.in, V);
    auto vdot_j = vdot->segment(tj.v_offset, tj.nv);
    tj.joint->DoCalcVelocityMapBias(pair.in, vdot_j);
    AddPairMap(V.data(), tj.nv, tj.parent, tj.child, xddot, vdot_j);
  }
}

void JointSpace::AddEffort(const State& state, const Eigen::VectorXd& tau,
                           Eigen::Ref<Eigen::VectorXd> f) const {
  ORTHODYN_DEMAND(tau.size() == nv_);
  for (const TreeJoint& tj : placement_) {
    if (tj.nv == 0) continue;
    const PairInput pair(tj.parent, tj.child, state);
    VelocityMap V(tj.nv, kPairCoords);
    tj.joint->DoCalcVelocityMap(pair.in, V);
    ScatterPair(V.data(), tj.nv, tj.parent, tj.child, tau.segment(tj.v_offset, tj.nv), f);
  }
}

void JointSpace::CalcVelocityMaps(const State& state, JointVelocityMaps* maps) const {
  maps->values_.resize(kPairCoords * nv_);  // no-op once sized
  maps->space_ = this;
  for (const TreeJoint& tj : placement_) {
    if (tj.nv == 0) continue;
    const PairInput pair(tj.parent, tj.child, state);
    tj.joint->DoCalcVelocityMap(
        pair.in, Eigen::Map<Eigen::MatrixXd>(maps->values_.data() + kPairCoords * tj.v_offset,
                                             tj.nv, kPairCoords));
  }
}

void JointSpace::GetVelocityDerivatives(const State& state, const JointVelocityMaps& maps,
                                        const Eigen::VectorXd& xddot, Eigen::VectorXd* vdot) const {
  CheckMaps(maps.space_ == this, "GetVelocityDerivatives");
  vdot->resize(nv_);
  for (const TreeJoint& tj : placement_) {
    if (tj.nv == 0) continue;
    const PairInput pair(tj.parent, tj.child, state);
    auto vdot_j = vdot->segment(tj.v_offset, tj.nv);
    tj.joint->DoCalcVelocityMapBias(pair.in, vdot_j);
    AddPairMap(maps.values_.data() + kPairCoords * tj.v_offset, tj.nv, tj.parent, tj.child, xddot,
               vdot_j);
  }
}

void JointSpace::AddEffort(const JointVelocityMaps& maps, const Eigen::VectorXd& tau,
                           Eigen::Ref<Eigen::VectorXd> f) const {
  CheckMaps(maps.space_ == this, "AddEffort");
  ORTHODYN_DEMAND(tau.size() == nv_);
  for (const TreeJoint& tj : placement_) {
    if (tj.nv == 0) continue;
    ScatterPair(maps.values_.data() + kPairCoords * tj.v_offset, tj.nv, tj.parent, tj.child,
                tau.segment(tj.v_offset, tj.nv), f);
  }
}

}  // namespace orthodyn
