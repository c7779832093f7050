// MuJoCo (Debian's libmujoco-dev) on the robots of Robot/*: the URDF of bench_robots.h's
// CommonUrdf without <visual> and <collision>, compiled with discardvisual and fusestatic, with
// contacts, joint limits and joint friction off (orthodyn simulates none of them), 1 ms steps.
// URDF <dynamics damping> is read by both engines (MuJoCo's dof_damping; orthodyn's joint damper);
// <dynamics friction> becomes MuJoCo's frictionloss, off here, and orthodyn does not simulate it.
//
// Before timing, each benchmark checks that both engines simulate the same mechanics at
// RandomInputs' state (CheckAccelerations), so that the times compare like with like.
#include "mujoco_peer_bench.h"

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace orthodyn::bench {
namespace {

static_assert(ORTHODYN_HAVE_MUJOCO, "mujoco_peer_bench.cc is built only where CMake found MuJoCo");

// Each engine's q̈ solves its own M q̈ = f, f = τ − b(q, v) − d v. Their f agree closely;
// their M less so: MuJoCo's compiler keeps each inertia tensor as principal moments and axes
// from mju_eig3, a Jacobi iteration that stops well short of round-off (reconstructed from the
// compiled model, panda_link1's izz = 0.009117 comes back as 0.00911702512; on 2·10⁴ random SPD
// tensors mju_eig3's error reaches 3·10⁻⁶ relative). So the check has two parts:
//  - M: max |M_MuJoCo − M_orthodyn| ≤ kMassTolerance · max |M|, loose enough for mju_eig3 and far
//    below what a wrong mass, inertia or joint frame changes;
//  - q̈ with one M: orthodyn's q̈ against M_orthodyn⁻¹ f_MuJoCo (MuJoCo's forces, orthodyn's mass
//    matrix), max |Δ| ≤ kQddTolerance · (1 + max |q̈|). orthodyn and Eigen solve M (cond ≤ 10⁴ on
//    these robots) to 10⁻¹² relative and MuJoCo evaluates f in double precision; 10⁻⁸ leaves room
//    for the inertia's small share in the Coriolis terms and catches any modelling difference (a
//    missing damper, an ignored coupling, a joint mapped wrongly).
// qdd_rel_diff reports what a user sees: max |q̈_MuJoCo − q̈_orthodyn| / (1 + max |q̈|), both parts.
constexpr double kMassTolerance = 1e-5;
constexpr double kQddTolerance = 1e-8;

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// MuJoCo reports run-time warnings (an unstable simulation) through this hook; the default
// also writes MUJOCO_LOG.TXT into the working directory.
void PrintWarning(const char* message) { std::fprintf(stderr, "MuJoCo warning: %s\n", message); }

std::string MuJoCoUrdf(const RobotCase& c, bool balance_inertia) {
  std::string xml = EraseElements(EraseElements(CommonUrdf(c), "visual"), "collision");
  size_t robot = 0;
  while ((robot = xml.find("<robot", robot)) != std::string::npos) {
    const char next = xml[robot + 6];
    if (next == ' ' || next == '\t' || next == '\n' || next == '\r' || next == '>') break;
    robot += 6;
  }
  const size_t gt = robot == std::string::npos ? robot : xml.find('>', robot);
  if (gt == std::string::npos) return xml;  // mj_loadXML will say what is wrong
  xml.insert(gt + 1, fmt::format("<mujoco><compiler discardvisual=\"true\" fusestatic=\"true\"{}/>"
                                 "</mujoco>",
                                 balance_inertia ? " balanceinertia=\"true\"" : ""));
  return xml;
}

// The robot in both engines at the same state, or why not.
struct Peer {
  std::optional<Robot> robot;
  std::unique_ptr<mjModel, ModelDeleter> m;
  std::unique_ptr<mjData, DataDeleter> d;
  bool balanced_inertia = false;
  // Per orthodyn coordinate k (URDF order): MuJoCo's qpos and dof address.
  std::vector<int> qpos_address, dof_address;
  Eigen::VectorXd q, v, tau;
  std::string error;
};

// anymal's fixed base link violates the triangle inequality, which MuJoCo's compiler refuses
// for every body; balanceinertia is used only for a file refused for that reason. The M check
// then tells whether a body that moves was changed.
void LoadMuJoCo(const RobotCase& c, Peer* peer) {
  const std::filesystem::path file = ScratchDirectory() / (c.name + ".mujoco.urdf");
  char error[1024] = "";
  for (const bool balance : {false, true}) {
    std::ofstream(file) << MuJoCoUrdf(c, balance);
    peer->m.reset(mj_loadXML(file.string().c_str(), nullptr, error, sizeof error));
    if (peer->m != nullptr) {
      peer->balanced_inertia = balance;
      break;
    }
    if (std::string(error).find("balanceinertia") == std::string::npos) break;
  }
  if (peer->m == nullptr) {
    peer->error = fmt::format("{}: MuJoCo cannot load {}: {}", c.name, file.string(), error);
    return;
  }
  peer->m->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_LIMIT | mjDSBL_FRICTIONLOSS;
  peer->m->opt.timestep = 1e-3;
  peer->d.reset(mj_makeData(peer->m.get()));
}

void MapJoints(const RobotCase& c, Peer* peer) {
  const mjModel* m = peer->m.get();
  const std::vector<std::string>& names = peer->robot->joint_names();
  if (m->njnt != static_cast<int>(names.size()) || m->nq != peer->robot->num_positions() ||
      m->nv != peer->robot->num_velocities()) {
    // Name the first MuJoCo joint orthodyn does not have, if that is the difference.
    for (int j = 0; j < m->njnt; ++j) {
      const char* mj_name = mj_id2name(m, mjOBJ_JOINT, j);
      const std::string name = mj_name == nullptr ? "#" + std::to_string(j) : mj_name;
      if (std::find(names.begin(), names.end(), name) == names.end()) {
        peer->error =
            fmt::format("{}: MuJoCo joint '{}' has no orthodyn counterpart", c.name, name);
        return;
      }
    }
    peer->error = fmt::format(
        "{}: MuJoCo has {} joints, nq = {}, nv = {}; orthodyn {} joints, {} positions, {} "
        "velocities",
        c.name, m->njnt, m->nq, m->nv, names.size(), peer->robot->num_positions(),
        peer->robot->num_velocities());
    return;
  }
  for (const std::string& name : names) {
    const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (j < 0) {
      peer->error = fmt::format("{}: orthodyn joint '{}' is not in MuJoCo's model", c.name, name);
      return;
    }
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) {
      peer->error = fmt::format("{}: joint '{}' is not a hinge or slide in MuJoCo", c.name, name);
      return;
    }
    peer->qpos_address.push_back(m->jnt_qposadr[j]);
    peer->dof_address.push_back(m->jnt_dofadr[j]);
  }
}

void SetMuJoCoState(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& tau,
                    Peer* peer) {
  mjData* d = peer->d.get();
  mj_resetData(peer->m.get(), d);
  for (size_t k = 0; k < peer->qpos_address.size(); ++k) {
    const Eigen::Index i = static_cast<Eigen::Index>(k);
    d->qpos[peer->qpos_address[k]] = q(i);
    d->qvel[peer->dof_address[k]] = v(i);
    d->qfrc_applied[peer->dof_address[k]] = tau(i);
  }
}

// The checks described at kMassTolerance; records the counters; on disagreement sets peer->error.
void CheckAccelerations(const RobotCase& c, Peer* peer, benchmark::State& bench) {
  const std::vector<std::string>& names = peer->robot->joint_names();
  const Eigen::Index n = static_cast<Eigen::Index>(names.size());
  const Eigen::VectorXd qdd = peer->robot->ForwardDynamics(peer->q, peer->v, peer->tau);
  peer->robot->SetState(peer->q, peer->v);
  const Eigen::MatrixXd M = peer->robot->MassMatrix();

  const mjModel* m = peer->m.get();
  mjData* d = peer->d.get();
  SetMuJoCoState(peer->q, peer->v, peer->tau, peer);
  mj_forward(m, d);
  std::vector<mjtNum> full(static_cast<size_t>(m->nv) * static_cast<size_t>(m->nv));
  mj_fullM(m, full.data(), d->qM);
  Eigen::MatrixXd M_mj(n, n);
  Eigen::VectorXd f_mj(n), qdd_mj(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int dof_i = peer->dof_address[static_cast<size_t>(i)];
    f_mj(i) = d->qfrc_smooth[dof_i];
    qdd_mj(i) = d->qacc[dof_i];
    for (Eigen::Index j = 0; j < n; ++j) {
      M_mj(i, j) =
          full[static_cast<size_t>(dof_i * m->nv + peer->dof_address[static_cast<size_t>(j)])];
    }
  }
  const double scale = 1.0 + qdd.cwiseAbs().maxCoeff();
  bench.counters["qdd_rel_diff"] = (qdd - qdd_mj).cwiseAbs().maxCoeff() / scale;

  Eigen::Index row = 0, col = 0;
  const double mass_diff = (M_mj - M).cwiseAbs().maxCoeff(&row, &col);
  const double mass_scale = M.cwiseAbs().maxCoeff();
  bench.counters["M_rel_diff"] = mass_diff / mass_scale;
  if (!(mass_diff <= kMassTolerance * mass_scale)) {
    peer->error = fmt::format(
        "{}: mass matrices differ at joints ('{}', '{}'): orthodyn {:.17g}, MuJoCo {:.17g} (|Δ| = "
        "{:.3g} > {:.0e} · max |M| = {:.3g})",
        c.name, names[static_cast<size_t>(row)], names[static_cast<size_t>(col)], M(row, col),
        M_mj(row, col), mass_diff, kMassTolerance, kMassTolerance * mass_scale);
    return;
  }

  const Eigen::VectorXd qdd_forces = M.ldlt().solve(f_mj);
  Eigen::Index worst = 0;
  const double diff = (qdd - qdd_forces).cwiseAbs().maxCoeff(&worst);
  bench.counters["qdd_same_M_rel_diff"] = diff / scale;
  if (!(diff <= kQddTolerance * scale)) {
    peer->error = fmt::format(
        "{}: q̈ differ at joint '{}' (with orthodyn's M for both): orthodyn {:.17g}, MuJoCo {:.17g} "
        "(its own M: {:.17g}; |Δ| = {:.3g} > {:.0e} · (1 + max |q̈|) = {:.3g})",
        c.name, names[static_cast<size_t>(worst)], qdd(worst), qdd_forces(worst), qdd_mj(worst),
        diff, kQddTolerance, kQddTolerance * scale);
  }
}

// Both engines loaded, joints mapped and q̈ checked; nullopt after SkipWithError.
std::optional<Peer> Prepare(const RobotCase& c, benchmark::State& bench) {
  mju_user_warning = PrintWarning;
  Peer peer;
  peer.robot.emplace(LoadRobot(c));
  RandomInputs(*peer.robot, &peer.q, &peer.v, &peer.tau);
  LoadMuJoCo(c, &peer);
  if (peer.error.empty()) MapJoints(c, &peer);
  if (peer.error.empty()) CheckAccelerations(c, &peer, bench);
  if (!peer.error.empty()) {
    bench.SkipWithError(peer.error.c_str());
    return std::nullopt;
  }
  bench.counters["dof"] = peer.m->nv;
  bench.counters["bodies"] = peer.m->nbody - 1;  // without the world
  if (peer.balanced_inertia) bench.counters["balanceinertia"] = 1;
  return peer;
}

void BM_MuJoCoForwardDynamics(benchmark::State& bench, const RobotCase& c) {
  std::optional<Peer> peer = Prepare(c, bench);
  if (!peer) return;
  const mjModel* m = peer->m.get();
  mjData* d = peer->d.get();
  SetMuJoCoState(peer->q, peer->v, peer->tau, &*peer);
  for (auto _ : bench) {
    mj_forward(m, d);
    benchmark::DoNotOptimize(d->qacc);
    benchmark::ClobberMemory();
  }
}

void BM_MuJoCoStep(benchmark::State& bench, const RobotCase& c) {
  std::optional<Peer> peer = Prepare(c, bench);
  if (!peer) return;
  const mjModel* m = peer->m.get();
  mjData* d = peer->d.get();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(peer->tau.size());
  SetMuJoCoState(peer->q, peer->v, zero, &*peer);
  // The restart of BM_RobotStep: the same 1 s of motion over and over.
  int steps = 0;
  for (auto _ : bench) {
    mj_step(m, d);
    if (++steps == 1000) {
      bench.PauseTiming();
      SetMuJoCoState(peer->q, peer->v, zero, &*peer);
      steps = 0;
      bench.ResumeTiming();
    }
  }
}

}  // namespace

void RegisterMuJoCoForwardDynamics(const RobotCase& c) {
  benchmark::RegisterBenchmark(("Peer/MuJoCo/ForwardDynamics/" + c.name).c_str(),
                               BM_MuJoCoForwardDynamics, c);
}

void RegisterMuJoCoStep(const RobotCase& c) {
  benchmark::RegisterBenchmark(("Peer/MuJoCo/Step/" + c.name).c_str(), BM_MuJoCoStep, c);
}

}  // namespace orthodyn::bench
