// RedundantRows: the report, and FindRedundantRows for a caller outside a run (the command line
// reports the rows once, at set-up). Detection itself is TangentKktSolver's
// (tangent_kkt_redundancy.cc), on the Jacobian it factors.
#include "orthodyn/solvers/redundant_rows.h"

#include <fmt/format.h>

#include <algorithm>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/workspace.h"
#include "solver_scratch.h"

namespace orthodyn {
namespace {

// The bodies of the shortest cycle through `joint`: a path between its two bodies over the other
// two-body joints (breadth first), "world" for the ground. Empty when there is none.
std::vector<std::string> LoopThrough(const Model& model, JointIndex joint) {
  const Joint& closing = model.joint(joint);
  if (closing.num_bodies() != 2) return {};
  // node 0 is the world, node b + 1 body b
  auto node = [](BodyIndex b) { return b == kWorld ? 0 : b.value() + 1; };
  const int n = model.num_bodies() + 1;
  std::vector<std::vector<int>> neighbours(static_cast<size_t>(n));
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& other = model.joint(JointIndex(j));
    if (j == joint.value() || other.num_bodies() != 2) continue;
    const int a = node(other.bodies()[0]), b = node(other.bodies()[1]);
    neighbours[static_cast<size_t>(a)].push_back(b);
    neighbours[static_cast<size_t>(b)].push_back(a);
  }
  const int start = node(closing.bodies()[0]), goal = node(closing.bodies()[1]);
  std::vector<int> previous(static_cast<size_t>(n), -1);
  previous[static_cast<size_t>(start)] = start;
  std::deque<int> queue = {start};
  while (!queue.empty() && previous[static_cast<size_t>(goal)] < 0) {
    const int at = queue.front();
    queue.pop_front();
    for (const int next : neighbours[static_cast<size_t>(at)]) {
      if (previous[static_cast<size_t>(next)] >= 0) continue;
      previous[static_cast<size_t>(next)] = at;
      queue.push_back(next);
    }
  }
  if (previous[static_cast<size_t>(goal)] < 0) return {};
  std::vector<std::string> path;
  for (int at = goal;; at = previous[static_cast<size_t>(at)]) {
    path.push_back(at == 0 ? "world" : model.body(BodyIndex(at - 1)).name());
    if (at == start) break;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace

std::string RedundantRows::Describe(const Model& model) const {
  if (rows.empty()) return "no redundant constraint rows";
  std::map<int, std::vector<int>> by_joint;  // joint → its redundant rows
  for (const Entry& e : rows) by_joint[e.joint.value()].push_back(e.row_of_joint);
  std::string text = fmt::format(
      "{} redundant constraint row{} (of {} joint rows) in {} joint{}, each given the compliance "
      "{:g} of its diagonal (multiplier zero: the other rows carry the reactions)",
      rows.size(), rows.size() == 1 ? "" : "s", num_joint_rows, by_joint.size(),
      by_joint.size() == 1 ? "" : "s", kRedundantRowCompliance);
  int described = 0;
  for (const auto& [j, joint_rows] : by_joint) {
    if (described == kMaxJointsDescribed) {
      const size_t rest = by_joint.size() - static_cast<size_t>(described);
      text += fmt::format("; and {} more joint{}", rest, rest == 1 ? "" : "s");
      break;
    }
    const Joint& joint = model.joint(JointIndex(j));
    text += fmt::format("; joint '{}' ({}) row{} {}", joint.name(), joint.type_name(),
                        joint_rows.size() == 1 ? "" : "s", fmt::join(joint_rows, ", "));
    const std::vector<std::string> loop = LoopThrough(model, JointIndex(j));
    if (!loop.empty()) text += fmt::format(", closing the loop {}", fmt::join(loop, " - "));
    ++described;
  }
  return text;
}

RedundantRows FindRedundantRows(const Model& model, const State& state) {
  Workspace ws(model);
  CalcForwardDynamics(model, state, &ws);
  return ws.scratch().kkt.redundant_rows();
}

}  // namespace orthodyn
