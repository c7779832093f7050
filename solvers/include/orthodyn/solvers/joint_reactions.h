#pragma once

#include <vector>

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

class Model;
struct State;
class Workspace;

/// The wrench a joint's constraint exerts on its child body (JointSpec::bodies[1]; for a joint
/// whose child is the world, the reaction on the world, i.e. minus that on the parent), reduced to
/// the origin of the child's joint frame. World axes.
struct JointReaction {
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();  ///< about `point`
  Vec3 point = Vec3::Zero();   ///< world position of the child joint frame's origin
};

/// Reactions of every joint from the multipliers of the last CalcForwardDynamics() on `state`:
/// the joint's generalized force Gᵀμ on the child, F = [Q | L], gives the force L's column and the
/// moment 2 vee(skew(Q Rᵀ)) about the body origin (DESIGN §1), moved to the joint point. Computed
/// only on request (DESIGN §6).
/// @pre ws holds forward dynamics for `state`.
ORTHODYN_EXPORT void CalcJointReactions(const Model& model, const State& state, const Workspace& ws,
                                        std::vector<JointReaction>* reactions);

}  // namespace orthodyn
