// Peer/MuJoCo/ForwardDynamics/<robot> and Peer/MuJoCo/Step/<robot>: MuJoCo's mj_forward and
// mj_step on the robot of Robot/ForwardDynamics/<robot> and Robot/Step/<robot>, at the same state.
// Defined by mujoco_peer_bench.cc where CMake found MuJoCo, else by mujoco_peer_stub.cc, whose
// benchmarks skip and say why.
#pragma once

#include "bench_robots.h"

namespace orthodyn::bench {

void RegisterMuJoCoForwardDynamics(const RobotCase& c);
void RegisterMuJoCoStep(const RobotCase& c);

}  // namespace orthodyn::bench
