#pragma once

#include "command_simulate.h"

namespace orthodyn::cli {

/// `orthodyn simulate SCENE`: the scene's integrator, step, tolerances and duration, each
/// overridden by its flag when that is given (--integrator, --dt, --rtol, --atol, --h-min,
/// --duration); its initial state; --out writes its <output> selection (scene_csv.h). Prints a
/// summary like the URDF one, headed `scene: <name> (<file>)`.
/// @return kExitOk, or kExitNumericalFailure after a NumericalError (rows written so far kept).
/// @throws BadInput for a flag that only applies to a URDF (--floating-base, --q0, --v0,
///   --base-pose, --base-twist, --batch, --threads: the scene says what they would) or a bad
///   value; SceneError for the file.
int RunSceneSimulate(const SimulateArguments& args);

}  // namespace orthodyn::cli
