#include "orthodyn/io/robot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "orthodyn/core/body.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/force_element.h"
#include "orthodyn/core/invariants.h"
#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/io/urdf_coordinates.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/workspace.h"

namespace orthodyn {
namespace {

// The robot's own energy balance replaces RATTLE's tracking, which only covers conservative models.
RattleOptions WithoutRattleEnergy(RattleOptions options) {
  options.track_energy = false;
  return options;
}

// RATTLE with the robot's Newton options; another integrator with its defaults. Robot tracks the
// energy balance itself (with the work of dampers and efforts), so the integrator does not.
std::unique_ptr<Integrator> MakeRobotIntegrator(const Model& model, const RobotOptions& options) {
  if (options.integrator == "rattle") {
    return std::make_unique<Rattle>(model, WithoutRattleEnergy(options.rattle));
  }
  return MakeIntegrator(options.integrator, model);
}

std::optional<BodyIndex> BaseBody(const UrdfModel& urdf) {
  if (urdf.free_bodies.empty()) return std::nullopt;
  if (urdf.free_bodies.size() > 1) {
    throw ModelError(fmt::format(
        "{}: body '{}': Robot supports one free body, the floating base, but the model has {} "
        "(floating joints); use Model and State directly",
        urdf.source, urdf.model.body(urdf.free_bodies[1]).name(), urdf.free_bodies.size()));
  }
  return urdf.free_bodies.front();
}

void CheckSize(const char* what, Eigen::Index size, int expected) {
  if (size != expected) {
    throw StateError(fmt::format("Robot: {} has {} entries, expected {}", what, size, expected));
  }
}

// ω̇ from R̈ = j(ω̇) R + j(ω) Ṙ (world axes).
Vec3 AngularAcceleration(const Mat3& R, const Mat3& Rdot, const Mat3& Rddot) {
  const Vec3 omega = Vee(Rdot * R.transpose());
  return Vee((Rddot - Skew(omega) * Rdot) * R.transpose());
}

// The queries' states are placed from joint coordinates (Place), or are the integrator's after a
// step: rotations to round-off or to its tolerance, judged body by body (workspace.h).
WorkspaceOptions QueryWorkspaceOptions() {
  WorkspaceOptions options;
  options.rotations_from_joint_coordinates = true;
  return options;
}

}  // namespace

struct Robot::Impl {
  Impl(UrdfModel loaded, const RobotOptions& options)
      : urdf(std::move(loaded)),
        base(BaseBody(urdf)),
        space(urdf.model, JointSpaceOptions{true}),
        maps(space),
        map(urdf, space),
        integrator(MakeRobotIntegrator(urdf.model, options)),
        dynamics(urdf.model, QueryWorkspaceOptions()),
        state(urdf.model),
        scratch(urdf.model) {
    IntegratorOptions step = options.step;
    if (options.integrator == "rattle") step.max_step_halvings = options.rattle.max_step_halvings;
    integrator->set_options(step);
    controlled = step.rtol > 0.0;
    track_energy = options.rattle.track_energy;
    const int nc = urdf.model.num_coordinates();
    extra_force = Eigen::VectorXd::Zero(nc);
    nonconservative_force = Eigen::VectorXd::Zero(nc);
    tau_space = Eigen::VectorXd::Zero(space.num_velocities());
    for (const auto& element : urdf.model.force_elements()) {
      has_nonconservative_elements = has_nonconservative_elements || !element->is_conservative();
    }
    SetUpJointSpaceDampers();
    SetUpQueries();
  }

  // The compliant elements (the URDF's <dynamics damping>, spring-dampers a caller added to the
  // model) as forces for forward dynamics from (q, v): a spring-damper on a tree joint's
  // coordinates is
  // τ = −k (q − q₀) − d v in joint space, where q and v are given, added to the efforts instead
  // of being evaluated from the bodies (its velocity map and the joint's coordinates again, per
  // element); the other compliant elements are evaluated as they are.
  void SetUpJointSpaceDampers() {
    const Model& m = urdf.model;
    const auto& elements = m.force_elements();
    for (size_t i = 0; i < elements.size(); ++i) {
      if (!m.is_compliant_element(i)) continue;
      const auto* spring = dynamic_cast<const JointSpringDamper*>(elements[i].get());
      if (spring != nullptr && space.velocity_offset(spring->joint()) >= 0 &&
          space.position_offset(spring->joint()) >= 0) {
        joint_space_dampers.push_back({space.position_offset(spring->joint()),
                                       space.velocity_offset(spring->joint()), spring});
      } else {
        other_compliant_elements.push_back(i);
      }
    }
  }

  // The queries' buffers, sized once so that the queries allocate nothing.
  void SetUpQueries() {
    const int nw = map.num_velocities();
    base_columns = base ? 6 : 0;
    nu = base_columns + nw;
    // The map's read-back indices: reading back 0, 1, 2, … gives the index each URDF coordinate
    // is read from.
    const Eigen::VectorXd q_index = map.FromSpacePositions(
        Eigen::VectorXd::LinSpaced(map.num_space_positions(), 0, map.num_space_positions() - 1));
    const Eigen::VectorXd v_index = map.FromSpaceVelocities(
        Eigen::VectorXd::LinSpaced(map.num_space_velocities(), 0, map.num_space_velocities() - 1));
    for (int k = 0; k < nw; ++k) {
      read_q.push_back(static_cast<int>(q_index(k)));
      read_v.push_back(static_cast<int>(v_index(k)));
    }
    const Eigen::MatrixXd C = map.VelocityMap();
    coupling.resize(static_cast<size_t>(C.rows()));
    for (int i = 0; i < C.rows(); ++i) {
      for (int k = 0; k < C.cols(); ++k) {
        if (C(i, k) != 0.0) coupling[static_cast<size_t>(i)].push_back({k, C(i, k)});
      }
    }
    q_now = Eigen::VectorXd::Zero(nw);
    v_now = Eigen::VectorXd::Zero(nw);
    q_space_now = Eigen::VectorXd::Zero(space.num_positions());
    v_space_now = Eigen::VectorXd::Zero(space.num_velocities());
    vdot_space = Eigen::VectorXd::Zero(space.num_velocities());
    unit_velocity = Eigen::VectorXd::Zero(6);
    for (const JointIndex j : space.tree_joints()) {
      unit_velocity.resize(
          std::max<Eigen::Index>(unit_velocity.size(), model().joint(j).num_velocities()));
    }
    unit_velocity.setZero();
    body_jacobians.assign(static_cast<size_t>(model().num_bodies()), Jacobian6::Zero(6, nu));
    jacobian_scratch = Jacobian6::Zero(6, nu);
    momentum_scratch = Jacobian6::Zero(6, nu);
    mass_matrix = Eigen::MatrixXd::Zero(nu, nu);
    bias = gravity_term = udot_query = Eigen::VectorXd::Zero(nu);
    query_force = Eigen::VectorXd::Zero(model().num_coordinates());
  }

  // After every change of `state`: the cached q, v and the queries' validity.
  // Everything derived from the state is recomputed on request, so a Step pays for none of it.
  void StateChanged() {
    joint_state_valid = jacobians_valid = mass_valid = bias_valid = gravity_valid = false;
  }

  void EnsureJointState() {
    if (joint_state_valid) return;
    space.GetPositions(state, &q_space_now);
    space.GetVelocities(state, &v_space_now);
    for (size_t k = 0; k < read_q.size(); ++k) {
      q_now(static_cast<Eigen::Index>(k)) = q_space_now(read_q[k]);
      v_now(static_cast<Eigen::Index>(k)) = v_space_now(read_v[k]);
    }
    joint_state_valid = true;
  }

  // World-aligned Jacobian of every body at its frame origin, rows (ω; ȧ), columns u. A tree
  // joint moves its child by the relative twist R_Jp (ω_rel, ṗ_rel) of Jc's origin (linear in v);
  // a point r of the child moves with ṗ = R_Jp ṗ_rel + R_Jp ω_rel × (r − o_Jc).
  void EnsureJacobians() {
    if (jacobians_valid) return;
    EnsureJointState();  // the joints' relative velocities need q
    for (Jacobian6& J : body_jacobians) J.setZero();
    if (base) {
      Jacobian6& J = body_jacobians[static_cast<size_t>(base->value())];
      J.leftCols<6>().setIdentity();
    }
    for (const JointIndex j : space.placement_order()) {
      const Joint& joint = model().joint(j);
      const JointSpec& spec = joint.spec();
      const BodyIndex parent = joint.bodies()[0], child = joint.bodies()[1];
      Jacobian6& J_C = body_jacobians[static_cast<size_t>(child.value())];
      const Mat3 R_C = state.R(child);
      const Vec3 a_C = state.a(child);
      Mat3 R_P = Mat3::Identity();
      if (parent != kWorld) {
        const Jacobian6& J_P = body_jacobians[static_cast<size_t>(parent.value())];
        R_P = state.R(parent);
        const Mat3 shift = Skew(a_C - state.a(parent));
        J_C = J_P;
        J_C.bottomRows<3>().noalias() -= shift * J_P.topRows<3>();
      }
      const Mat3 R_Jp = R_P * spec.X_PJ.leftCols<3>();
      const Vec3 r = -R_C * spec.X_CJ.col(3);  // a_C − o_Jc
      const int nv = joint.num_velocities();
      const auto qj = q_space_now.segment(space.position_offset(j), joint.num_positions());
      for (int i = 0; i < nv; ++i) {
        unit_velocity(i) = 1.0;
        Vec3 omega_rel, pdot_rel;
        joint.CalcRelativeVelocity(qj, unit_velocity.head(nv), &omega_rel, &pdot_rel);
        unit_velocity(i) = 0.0;
        const Vec3 omega = R_Jp * omega_rel;
        Vec6 column;
        column << omega, R_Jp * pdot_rel + omega.cross(r);
        for (const Coupling& c : coupling[static_cast<size_t>(space.velocity_offset(j) + i)]) {
          J_C.col(base_columns + c.source) += c.scale * column;
        }
      }
    }
    jacobians_valid = true;
  }

  // M = Σ_b J_bᵀ M6_b J_b, J_b in body axes (the tangent inertia's).
  void EnsureMassMatrix() {
    if (mass_valid) return;
    EnsureJacobians();
    mass_matrix.setZero();
    for (int b = 0; b < model().num_bodies(); ++b) {
      const Mat3 Rt = state.R(BodyIndex(b)).transpose();
      const Jacobian6& J = body_jacobians[static_cast<size_t>(b)];
      jacobian_scratch.topRows<3>().noalias() = Rt * J.topRows<3>();
      jacobian_scratch.bottomRows<3>().noalias() = Rt * J.bottomRows<3>();
      momentum_scratch.noalias() = model().body(BodyIndex(b)).tangent_inertia() * jacobian_scratch;
      mass_matrix.noalias() += jacobian_scratch.transpose() * momentum_scratch;
    }
    // exactly symmetric
    for (int i = 0; i < nu; ++i) {
      for (int k = 0; k < i; ++k) {
        mass_matrix(i, k) = mass_matrix(k, i) = 0.5 * (mass_matrix(i, k) + mass_matrix(k, i));
      }
    }
    mass_valid = true;
  }

  // −M u̇₀ at `s` (same x as the state), u̇₀ the forward dynamics under gravity alone: the force
  // elements other than gravity (dampers, springs) are cancelled by an opposite extra force.
  void CalcBias(const State& s, Eigen::VectorXd* out) {
    EnsureMassMatrix();
    query_force.setZero();
    for (const auto& element : model().force_elements()) {
      if (dynamic_cast<const Gravity*>(element.get()) == nullptr) {
        element->AddGeneralizedForce(model(), s, query_force);
      }
    }
    query_force = -query_force;
    CalcForwardDynamics(model(), s, &dynamics, &query_force);
    dynamics_current = false;
    space.GetVelocityDerivatives(s, dynamics.xddot, &vdot_space);
    if (base) {
      const BodyIndex b = *base;
      const Eigen::Map<const Mat34> Xddot(dynamics.xddot.data() + kBodyCoords * b.value());
      udot_query.head<3>() =
          AngularAcceleration(s.R(b), s.Xdot(b).leftCols<3>(), Xddot.leftCols<3>());
      udot_query.segment<3>(3) = Xddot.col(3);
    }
    for (size_t k = 0; k < read_v.size(); ++k) {
      udot_query(base_columns + static_cast<Eigen::Index>(k)) = vdot_space(read_v[k]);
    }
    out->noalias() = -mass_matrix * udot_query;
  }

  void EnsureBias() {
    if (bias_valid) return;
    CalcBias(state, &bias);
    bias_valid = true;
  }

  void EnsureGravity() {
    if (gravity_valid) return;
    scratch.t = state.t;
    scratch.x = state.x;
    scratch.reference_positions = state.reference_positions;  // the same angles, turns and all
    scratch.xdot.setZero();
    CalcBias(scratch, &gravity_term);
    gravity_valid = true;
  }

  const UrdfFrame& Frame(std::string_view link) const {
    const UrdfFrame* frame = urdf.FindFrame(link);
    if (frame == nullptr) {
      throw std::out_of_range(
          fmt::format("Robot: {}: no link '{}' (left out, or not in the file)", urdf.source, link));
    }
    return *frame;
  }

  const Model& model() const { return urdf.model; }

  double Energy(const State& s) const {
    double E = KineticEnergy(model(), s);
    for (const auto& element : model().force_elements()) {
      if (element->is_conservative()) E += element->PotentialEnergy(model(), s);
    }
    return E;
  }

  // f_nc · ẋ, the power of the force elements the potential does not account for (dampers). It
  // depends on the state only, so the value at the end of a step serves the next step's start.
  double ElementPower() {
    if (!has_nonconservative_elements) return 0.0;
    nonconservative_force.setZero();
    for (const auto& element : model().force_elements()) {
      if (!element->is_conservative()) {
        element->AddGeneralizedForce(model(), state, nonconservative_force);
      }
    }
    return nonconservative_force.dot(state.xdot);
  }

  // The efforts' power Vᵀτ · ẋ at the current state.
  double EffortPower() {
    if (!has_effort) return 0.0;
    nonconservative_force.setZero();
    space.AddEffort(state, tau_space, nonconservative_force);
    return nonconservative_force.dot(state.xdot);
  }

  void StartRun(double t) {
    state.t = t;
    StateChanged();
    integrator->Restart();
    has_effort = false;
    tau_space.setZero();
    energy = EnergyBalance{};
    energy.conservative = !has_nonconservative_elements;
    if (track_energy) {
      energy.initial = Energy(state);
      element_power = ElementPower();
    }
    dynamics_current = false;
  }

  // Joint springs and dampers are compliant rows of RATTLE's system by default (stable at any
  // step); elements on the explicit path rely on RATTLE's step rejection.
  void Advance(double h) {
    AdvanceOnce(h);
    StateChanged();
  }

  void AdvanceOnce(double h) {
    extra_force.setZero();
    if (has_effort) space.AddEffort(state, tau_space, extra_force);
    // The trapezoidal rule for W needs the power at both ends under this step's efforts; the
    // efforts' force at x_n is extra_force itself.
    const double power_before = element_power + extra_force.dot(state.xdot);
    if (controlled) {
      integrator->Advance(&state, state.t + h, h, has_effort ? &extra_force : nullptr);
    } else {
      integrator->Step(&state, h, has_effort ? &extra_force : nullptr);
    }
    dynamics_current = false;
    if (!track_energy) return;
    element_power = ElementPower();
    const double power_after = element_power + EffortPower();
    energy.conservative = energy.conservative && !has_effort;
    energy.work += 0.5 * h * (power_before + power_after);
    const double drift = std::abs(Energy(state) - energy.initial - energy.work);
    energy.max_drift = std::max(energy.max_drift, drift);
  }

  void SetBase(State* s, const BasePose& pose, const BaseTwist& twist) const {
    if (!base) return;
    s->SetBody(*base, pose.R, pose.p, twist.omega, twist.v, VelocityFrame::kWorldAxes);
  }

  void Place(const Eigen::VectorXd& q, const Eigen::VectorXd& v, State* s) {
    CheckSize("q", q.size(), map.num_positions());
    CheckSize("v", v.size(), map.num_velocities());
    if (!q.allFinite() || !v.allFinite()) throw StateError("Robot: q or v is not finite");
    map.ToSpacePositions(q, &q_space);
    map.ToSpaceVelocities(v, &v_space);
    space.SetState(q_space, v_space, s);
  }

  void MapEfforts(const Eigen::VectorXd& tau_urdf, Eigen::VectorXd* tau_joint_space) const {
    if (tau_urdf.size() != map.num_velocities()) {
      throw std::invalid_argument(fmt::format("Robot: tau has {} entries, expected {}",
                                              tau_urdf.size(), map.num_velocities()));
    }
    if (!tau_urdf.allFinite()) throw std::invalid_argument("Robot: tau is not finite");
    map.ToSpaceEfforts(tau_urdf, tau_joint_space);
  }

  // Forward dynamics at `s` under joint-space efforts, into `dynamics`; leaves the velocity maps
  // at s in `maps`. With `compliant_in_efforts`, the efforts already hold the joint-space
  // dampers' (AddJointSpaceDampers) and only the other compliant elements are evaluated here.
  void CalcDynamics(const State& s, const Eigen::VectorXd& efforts,
                    bool compliant_in_efforts = false) {
    dynamics_current = false;
    extra_force.setZero();
    space.CalcVelocityMaps(s, &maps);
    space.AddEffort(maps, efforts, extra_force);
    if (!compliant_in_efforts) {
      CalcForwardDynamics(model(), s, &dynamics, &extra_force);
      return;
    }
    const auto& elements = model().force_elements();
    for (const size_t i : other_compliant_elements) {
      elements[i]->AddGeneralizedForce(model(), s, extra_force);
    }
    CalcForwardDynamics(model(), s, &dynamics, &extra_force, ForceSelection::kExplicitOnly);
  }

  // efforts += −k (q − q₀) − d v of each joint-space damper, at the q_space and v_space that
  // Place() just set.
  void AddJointSpaceDampers(Eigen::VectorXd* efforts) const {
    for (const JointSpaceDamper& e : joint_space_dampers) {
      const JointSpringDamper& spring = *e.element;
      const Eigen::Index n = spring.rest_position().size();
      auto tau = efforts->segment(e.v_offset, n);
      if (spring.damping() != 0.0) tau -= spring.damping() * v_space.segment(e.v_offset, n);
      if (spring.stiffness() != 0.0) {
        tau -= spring.stiffness() * (q_space.segment(e.q_offset, n) - spring.rest_position());
      }
    }
  }

  void EnsureDynamicsAtState() {
    if (dynamics_current) return;
    CalcDynamics(state, tau_space);
    dynamics_current = true;
  }

  UrdfModel urdf;
  std::optional<BodyIndex> base;
  JointSpace space;
  JointVelocityMaps maps;  // at the state of the last CalcDynamics
  struct JointSpaceDamper {
    int q_offset, v_offset;
    const JointSpringDamper* element;
  };
  std::vector<JointSpaceDamper> joint_space_dampers;
  std::vector<size_t> other_compliant_elements;
  UrdfJointMap map;
  std::unique_ptr<Integrator> integrator;
  bool controlled = false;  // error control: each Step(h) is an Advance over h
  // Forward dynamics on request (q̈, reactions) has its own factor, so that asking for it never
  // disturbs the factor RATTLE reuses in its next step.
  Workspace dynamics;
  State state, scratch;
  Eigen::VectorXd tau_space;  // the efforts of the simulation, held over each step
  Eigen::VectorXd query_tau_space, extra_force, nonconservative_force;
  Eigen::VectorXd q_space, v_space, vdot_space, vdot;
  std::vector<JointReaction> reactions;
  // Queries (see the class comment): caches valid until the state changes.
  struct Coupling {
    int source = 0;  // the URDF coordinate a JointSpace velocity follows
    double scale = 1.0;
  };
  std::vector<std::vector<Coupling>> coupling;  // per JointSpace velocity: v_space = C w
  std::vector<int> read_q, read_v;  // URDF coordinate k is q_space(read_q[k]), v_space(read_v[k])
  int base_columns = 0, nu = 0;
  Eigen::VectorXd q_now, v_now, q_space_now, v_space_now;
  Eigen::VectorXd unit_velocity;          // e_i for CalcRelativeVelocity, the largest joint nv
  std::vector<Jacobian6> body_jacobians;  // per body, world-aligned at its origin, 6 × nu
  Jacobian6 jacobian_scratch, momentum_scratch;
  Eigen::MatrixXd mass_matrix;
  Eigen::VectorXd bias, gravity_term, udot_query, query_force;
  bool joint_state_valid = false, jacobians_valid = false, mass_valid = false, bias_valid = false,
       gravity_valid = false;
  bool has_nonconservative_elements = false;
  bool has_effort = false;
  bool dynamics_current = false;
  bool track_energy = true;
  double element_power = 0.0;  // ElementPower() at the current state
  EnergyBalance energy;
};

Robot Robot::FromUrdfFile(const std::filesystem::path& path, const RobotOptions& options) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  return FromUrdfFile(path, registry, options);
}

Robot Robot::FromUrdfFile(const std::filesystem::path& path, const JointRegistry& registry,
                          const RobotOptions& options) {
  return Robot(LoadUrdfFile(path, registry, options.urdf), options);
}

namespace {
RobotOptions WithRattle(RattleOptions rattle) {
  RobotOptions options;
  options.rattle = rattle;
  return options;
}
}  // namespace

Robot::Robot(UrdfModel urdf, RattleOptions rattle_options)
    : Robot(std::move(urdf), WithRattle(rattle_options)) {}

Robot::Robot(UrdfModel urdf, const RobotOptions& options)
    : impl_(std::make_unique<Impl>(std::move(urdf), options)) {
  impl_->Place(Eigen::VectorXd::Zero(num_positions()), Eigen::VectorXd::Zero(num_velocities()),
               &impl_->state);
  impl_->StartRun(0.0);
}

Robot::Robot(Robot&&) noexcept = default;
Robot& Robot::operator=(Robot&&) noexcept = default;
Robot::~Robot() = default;

const Model& Robot::model() const { return impl_->model(); }
const UrdfInfo& Robot::info() const { return impl_->urdf; }
const std::vector<std::string>& Robot::joint_names() const { return impl_->urdf.joint_names; }
int Robot::num_positions() const { return impl_->map.num_positions(); }
int Robot::num_velocities() const { return impl_->map.num_velocities(); }
bool Robot::floating_base() const { return impl_->base.has_value(); }
int Robot::num_dofs() const { return impl_->nu; }

void Robot::SetState(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t) {
  if (!std::isfinite(t)) throw StateError("Robot: t is not finite");
  impl_->Place(q, v, &impl_->state);
  impl_->StartRun(t);
}

void Robot::SetState(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const BasePose& base,
                     const BaseTwist& base_twist, double t) {
  if (!std::isfinite(t)) throw StateError("Robot: t is not finite");
  // Validate everything before touching the state, so that a bad input leaves it as it was.
  impl_->SetBase(&impl_->scratch, base, base_twist);
  impl_->Place(q, v, &impl_->scratch);
  impl_->state.x = impl_->scratch.x;
  impl_->state.xdot = impl_->scratch.xdot;
  impl_->state.reference_positions = impl_->scratch.reference_positions;
  impl_->StartRun(t);
}

void Robot::Step(double h, const Eigen::VectorXd& tau) {
  Impl& r = *impl_;
  r.MapEfforts(tau, &r.tau_space);
  r.has_effort = r.has_effort || !tau.isZero(0.0);
  r.Advance(h);
}

void Robot::Step(double h) {
  Impl& r = *impl_;
  r.tau_space.setZero();
  r.Advance(h);
}

double Robot::time() const { return impl_->state.t; }

const Eigen::VectorXd& Robot::q() const {
  impl_->EnsureJointState();
  return impl_->q_now;
}
const Eigen::VectorXd& Robot::v() const {
  impl_->EnsureJointState();
  return impl_->v_now;
}

BasePose Robot::base_pose() const {
  if (!impl_->base) return {};
  return {impl_->state.R(*impl_->base), impl_->state.a(*impl_->base)};
}

BaseTwist Robot::base_twist() const {
  if (!impl_->base) return {};
  const BodyIndex b = *impl_->base;
  return {impl_->state.AngularVelocityWorld(b), impl_->state.Xdot(b).col(3)};
}

Eigen::VectorXd Robot::qdd() const {
  Impl& r = *impl_;
  r.EnsureDynamicsAtState();
  r.space.GetVelocityDerivatives(r.state, r.dynamics.xddot, &r.vdot_space);
  return r.map.FromSpaceVelocities(r.vdot_space);
}

Mat34 Robot::LinkPose(std::string_view link) const {
  const UrdfFrame& frame = impl_->Frame(link);
  if (frame.body == kWorld) return frame.X_BF;
  const auto X_WB = impl_->state.X(frame.body);
  Mat34 X_WF;
  X_WF.leftCols<3>() = X_WB.leftCols<3>() * frame.X_BF.leftCols<3>();
  X_WF.col(3) = X_WB.leftCols<3>() * frame.X_BF.col(3) + X_WB.col(3);
  return X_WF;
}

SpatialVelocity Robot::LinkVelocity(std::string_view link, VelocityFrame frame) const {
  const UrdfFrame& f = impl_->Frame(link);
  if (f.body == kWorld) return {};
  const State& s = impl_->state;
  const Mat3 R_WB = s.R(f.body);
  SpatialVelocity V;
  V.omega = s.AngularVelocityWorld(f.body);
  V.v = s.Xdot(f.body).col(3) + V.omega.cross(R_WB * f.X_BF.col(3));
  if (frame == VelocityFrame::kBodyAxes) {
    const Mat3 R_WF = R_WB * f.X_BF.leftCols<3>();
    V.omega = R_WF.transpose() * V.omega;
    V.v = R_WF.transpose() * V.v;
  }
  return V;
}

Jacobian6 Robot::LinkJacobian(std::string_view link, VelocityFrame frame) const {
  Jacobian6 J(6, num_dofs());
  LinkJacobian(link, frame, &J);
  return J;
}

void Robot::LinkJacobian(std::string_view link, VelocityFrame frame, Jacobian6* J) const {
  Impl& r = *impl_;
  const UrdfFrame& f = r.Frame(link);
  J->resize(6, r.nu);
  if (f.body == kWorld) {
    J->setZero();
    return;
  }
  r.EnsureJacobians();
  const Jacobian6& J_B = r.body_jacobians[static_cast<size_t>(f.body.value())];
  const Mat3 R_WB = r.state.R(f.body);
  const Mat3 shift = Skew(R_WB * f.X_BF.col(3));  // the frame's origin less the body's
  if (frame == VelocityFrame::kWorldAxes) {
    *J = J_B;
    J->bottomRows<3>().noalias() -= shift * J_B.topRows<3>();
    return;
  }
  const Mat3 R_FW = (R_WB * f.X_BF.leftCols<3>()).transpose();
  r.jacobian_scratch = J_B;
  r.jacobian_scratch.bottomRows<3>().noalias() -= shift * J_B.topRows<3>();
  J->topRows<3>().noalias() = R_FW * r.jacobian_scratch.topRows<3>();
  J->bottomRows<3>().noalias() = R_FW * r.jacobian_scratch.bottomRows<3>();
}

Eigen::MatrixXd Robot::MassMatrix() const {
  Eigen::MatrixXd M(num_dofs(), num_dofs());
  MassMatrix(&M);
  return M;
}

void Robot::MassMatrix(Eigen::MatrixXd* M) const {
  impl_->EnsureMassMatrix();
  *M = impl_->mass_matrix;  // same size after the first call: no allocation
}

Eigen::VectorXd Robot::InverseDynamics(const Eigen::VectorXd& udot) const {
  Eigen::VectorXd tau(num_dofs());
  InverseDynamics(udot, &tau);
  return tau;
}

void Robot::InverseDynamics(const Eigen::VectorXd& udot, Eigen::VectorXd* tau) const {
  Impl& r = *impl_;
  if (udot.size() != r.nu) {
    throw std::invalid_argument(fmt::format(
        "Robot::InverseDynamics(): {}: udot has {} entries, expected num_dofs() = {}{}",
        r.urdf.source, udot.size(), r.nu, r.base ? " (6 for the floating base first)" : ""));
  }
  if (!udot.allFinite()) {
    throw std::invalid_argument("Robot::InverseDynamics(): udot is not finite");
  }
  r.EnsureBias();
  tau->resize(r.nu);
  *tau = r.bias;
  tau->noalias() += r.mass_matrix * udot;
}

Eigen::VectorXd Robot::BiasTerm() const {
  Eigen::VectorXd b(num_dofs());
  BiasTerm(&b);
  return b;
}

void Robot::BiasTerm(Eigen::VectorXd* b) const {
  impl_->EnsureBias();
  *b = impl_->bias;
}

Eigen::VectorXd Robot::GravityTerm() const {
  Eigen::VectorXd g(num_dofs());
  GravityTerm(&g);
  return g;
}

void Robot::GravityTerm(Eigen::VectorXd* g) const {
  impl_->EnsureGravity();
  *g = impl_->gravity_term;
}

double Robot::mass() const {
  double m = info().world_mass;
  for (int b = 0; b < model().num_bodies(); ++b) m += model().body(BodyIndex(b)).mass();
  return m;
}

Vec3 Robot::CenterOfMass() const {
  const State& s = impl_->state;
  Vec3 moment = info().world_mass * info().world_com;
  for (int b = 0; b < model().num_bodies(); ++b) {
    const Body& body = model().body(BodyIndex(b));
    moment += body.mass() * (s.R(BodyIndex(b)) * body.com() + s.a(BodyIndex(b)));
  }
  return moment / mass();
}

Vec3 Robot::CenterOfMassVelocity() const {
  const State& s = impl_->state;
  Vec3 momentum = Vec3::Zero();
  for (int b = 0; b < model().num_bodies(); ++b) {
    const Body& body = model().body(BodyIndex(b));
    momentum += body.mass() *
                (s.Xdot(BodyIndex(b)).leftCols<3>() * body.com() + s.Xdot(BodyIndex(b)).col(3));
  }
  return momentum / mass();
}

JointReaction Robot::Reaction(std::string_view joint) const {
  Impl& r = *impl_;
  const std::optional<JointIndex> j = r.model().FindJoint(joint);
  if (!j) {
    throw std::out_of_range(fmt::format(
        "Robot: {}: joint '{}' is not a joint of the model (a merged fixed joint has no "
        "constraint; load with merge_fixed = false to see its wrench)",
        r.urdf.source, joint));
  }
  r.EnsureDynamicsAtState();
  CalcJointReactions(r.model(), r.state, r.dynamics, &r.reactions);
  return r.reactions[static_cast<size_t>(j->value())];
}

Eigen::VectorXd Robot::ForwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                       const Eigen::VectorXd& tau) const {
  Eigen::VectorXd qdd;
  ForwardDynamics(q, v, tau, &qdd);
  return qdd;
}

void Robot::ForwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                            const Eigen::VectorXd& tau, Eigen::VectorXd* qdd) const {
  if (floating_base()) {
    throw std::logic_error(
        fmt::format("Robot::ForwardDynamics(): {} has a floating base: pass its pose and twist",
                    impl_->urdf.source));
  }
  ForwardDynamics(q, v, tau, BasePose{}, BaseTwist{}, nullptr, qdd);
}

Eigen::VectorXd Robot::ForwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                       const Eigen::VectorXd& tau, const BasePose& base,
                                       const BaseTwist& base_twist,
                                       BaseAcceleration* base_acceleration) const {
  Eigen::VectorXd qdd;
  ForwardDynamics(q, v, tau, base, base_twist, base_acceleration, &qdd);
  return qdd;
}

void Robot::ForwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                            const Eigen::VectorXd& tau, const BasePose& base,
                            const BaseTwist& base_twist, BaseAcceleration* base_acceleration,
                            Eigen::VectorXd* qdd) const {
  Impl& r = *impl_;
  r.SetBase(&r.scratch, base, base_twist);
  r.Place(q, v, &r.scratch);
  r.MapEfforts(tau, &r.query_tau_space);
  r.AddJointSpaceDampers(&r.query_tau_space);
  r.CalcDynamics(r.scratch, r.query_tau_space, /*compliant_in_efforts=*/true);
  r.space.GetVelocityDerivatives(r.scratch, r.maps, r.dynamics.xddot, &r.vdot_space);
  if (qdd->size() != r.map.num_velocities()) qdd->resize(r.map.num_velocities());
  r.map.FromSpaceVelocities(r.vdot_space, qdd);
  if (base_acceleration != nullptr) {
    *base_acceleration = BaseAcceleration{};
    if (r.base) {
      const BodyIndex b = *r.base;
      const Eigen::Map<const Mat34> Xddot(r.dynamics.xddot.data() + kBodyCoords * b.value());
      base_acceleration->omega_dot =
          AngularAcceleration(r.scratch.R(b), r.scratch.Xdot(b).leftCols<3>(), Xddot.leftCols<3>());
      base_acceleration->v_dot = Xddot.col(3);
    }
  }
}

const State& Robot::state() const { return impl_->state; }
const IntegratorStats& Robot::stats() const { return impl_->integrator->stats(); }
const EnergyBalance& Robot::energy() const { return impl_->energy; }

}  // namespace orthodyn
