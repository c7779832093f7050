#pragma once

#include "orthodyn/core/types.h"

namespace orthodyn {

/// vec([I | 0]): the world's coordinates, where a JointInput points for a joint attached to kWorld.
inline constexpr double kWorldCoordinates[kBodyCoords] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
/// The world's velocity: zero.
inline constexpr double kWorldVelocity[kBodyCoords] = {};

}  // namespace orthodyn
