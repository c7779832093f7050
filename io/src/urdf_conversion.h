#pragma once

// The last stage of loading a URDF: the checked tree (urdf_tree.h) as orthodyn's bodies, frames,
// joint specs, dampers and mimic couplings in a ModelBuilder. Each merged body is checked here,
// after merging: what is simulated must be physical (up to round-off), while a non-physical link
// that is merged into a physical body, or welded to the world, only gets a warning.

#include "orthodyn/core/model.h"
#include "orthodyn/io/urdf_loader.h"
#include "urdf_document.h"
#include "urdf_tree.h"

namespace orthodyn {
class JointRegistry;
}

namespace orthodyn::internal {

/// Adds the tree's bodies, joints, dampers and mimic couplings to `builder`, and fills info's
/// frames, joint lists, mimics, free bodies, left_out and warnings.
/// @throws UrdfError naming the link or joint at its line: a body that is not physical after
///   merging, a joint the registry or the builder refuses, a bad <mimic>.
void AddUrdfTree(UrdfTree* tree, const UrdfDocument& doc, const JointRegistry& registry,
                 ForcePath damping, UrdfInfo* info, ModelBuilder* builder);

}  // namespace orthodyn::internal
