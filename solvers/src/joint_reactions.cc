#include "orthodyn/solvers/joint_reactions.h"

#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/solvers/workspace.h"
#include "solver_scratch.h"

namespace orthodyn {

void CalcJointReactions(const Model& model, const State& state, const Workspace& ws,
                        std::vector<JointReaction>* reactions) {
  ws.CheckBelongsTo(model);
  ORTHODYN_DEMAND(state.x == ws.scratch().x_factored);
  reactions->resize(static_cast<size_t>(model.num_joints()));
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    JointReaction& out = (*reactions)[static_cast<size_t>(j)];
    const int k_child = joint.num_bodies() > 1 ? 1 : 0;
    const bool on_world = joint.bodies()[static_cast<size_t>(k_child)] == kWorld;
    // The wrench on the world is minus that on the (moving) parent.
    const int k = on_world ? 0 : k_child;
    const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
    if (b == kWorld) continue;
    const auto mu = ws.mu.segment(model.joint_row_offset(JointIndex(j)), joint.num_rows());
    const Vec12 generalized =
        ws.scratch().kkt.joint_jacobian(j).middleCols<kBodyCoords>(kBodyCoords * k).transpose() *
        mu;
    const Eigen::Map<const Mat34> F(generalized.data());
    const Mat3 R = state.R(b);
    const Vec3 force = F.col(3);
    const Vec3 torque_about_origin = 2.0 * Vee(F.leftCols<3>() * R.transpose());
    const Mat34& X_J = k == 1 ? joint.spec().X_CJ : joint.spec().X_PJ;
    const Vec3 point = R * X_J.col(3) + state.a(b);
    const double sign = on_world ? -1.0 : 1.0;
    out.point = point;
    out.force = sign * force;
    out.torque = sign * (torque_about_origin - (point - state.a(b)).cross(force));
  }
}

}  // namespace orthodyn
