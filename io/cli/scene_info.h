#pragma once

#include "command_info.h"

namespace orthodyn::cli {

/// `orthodyn info scene.xml`: what the scene builds — the included URDFs (with what their loader
/// left out and warned about), the bodies (particles, free bodies), the joints (tree joints and
/// the ones that close loops), the force elements and the path each takes, gravity, the rows of
/// the saddle-point system, the integrator, duration and reference, and the warnings.
/// @throws BadInput for --floating-base with a scene; SceneError for a scene that cannot be
///   loaded.
int RunSceneInfo(const InfoArguments& args);

}  // namespace orthodyn::cli
