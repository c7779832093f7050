#pragma once

#include "command_dynamics.h"

namespace orthodyn::cli {

/// `orthodyn dynamics scene.xml`: forward dynamics at the scene's initial state (its <state>, its
/// force elements at t = 0). Prints one JSON object on one line:
/// {"scene": name, "time": 0, "bodies": [...], "a_ddot": [[3]...], "omega_dot": [[3]...],
///  "joints": [...], "coordinates": [...], "qdd": [...]}:
/// each body's origin acceleration and angular acceleration (world axes), then the tree joints'
/// accelerations (JointSpace order, one per joint velocity; "coordinates" names them when a joint
/// has several). Numbers as %.17g.
/// @throws BadInput for --q, --v, --tau or a URDF-only flag with a scene; SceneError for a scene
///   that cannot be loaded; NumericalError if the solve fails or gives a non-finite acceleration.
int RunSceneDynamics(const DynamicsArguments& args);

}  // namespace orthodyn::cli
