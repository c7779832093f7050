#pragma once

// The second stage of loading a URDF: urdfdom's links and joints as a checked tree, in document
// order, grouped into the bodies orthodyn simulates — links joined by fixed joints merged, massless
// leaves dropped, the root welded to the world or free (UrdfOptions::floating_base). Each link's
// inertia is checked here on its own: a bad number is an error, a non-physical inertia only a
// finding (PrincipalMoments), because what is simulated is the merged body, checked when it is
// built (urdf_conversion.h).

#include <urdf_model/model.h>

#include <map>
#include <string>
#include <vector>

#include "orthodyn/core/body.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/joint.h"
#include "orthodyn/core/types.h"
#include "orthodyn/io/urdf_loader.h"
#include "urdf_document.h"

namespace orthodyn::internal {

struct TreeLink {
  std::string name;
  urdf::LinkConstSharedPtr link;
  int parent_joint = -1;          // index into UrdfTree::joints
  std::vector<int> child_joints;  // in document order
  bool has_mass = false;
  double mass = 0.0;
  Vec3 com = Vec3::Zero();   // in the link frame
  Mat3 J_G = Mat3::Zero();   // about the centre of mass, link axes
  PrincipalMoments moments;  // of J_G, when has_mass
  int group = -1;
  Mat34 X_GL = Mat34::Identity();  // the link in its group's frame (the group's root link)
};

struct TreeJoint {
  std::string name;
  urdf::JointConstSharedPtr joint;
  int parent = -1, child = -1;  // link indices
  Mat34 X_PC = Mat34::Identity();
  Vec3 axis = Vec3::UnitX();
  // filled by the conversion:
  JointIndex model_joint;  // when it became a model joint
};

/// Links joined by fixed joints: one body, part of the world, or left out.
struct TreeGroup {
  enum class Kind { kWorld, kBody, kDropped };
  int root_link = -1;
  int parent_joint = -1;  // the joint that attaches it; -1 for the root group
  int parent_group = -1;
  std::vector<int> links;  // root_link first, then in depth-first order
  std::vector<int> child_groups;
  double mass = 0.0;          // its own links
  double subtree_mass = 0.0;  // with every group below
  Kind kind = Kind::kBody;
  bool free = false;  // a body without a tree joint
  // filled by the conversion:
  BodyIndex body = kWorld;
};

bool IsMovable(int type);
bool IsOneDof(int type);
const char* TypeName(int type);
/// The message of a ModelError from Body(), without its "Body(): body 'x': " prefix.
std::string BodyProblem(const ModelError& e, const std::string& name);

/// The checked tree. Groups come in depth-first order (children after parents), group 0 holds the
/// root link.
struct UrdfTree {
  std::vector<TreeLink> links;
  std::vector<TreeJoint> joints;
  std::map<std::string, int> link_index, joint_index;
  std::vector<TreeGroup> groups;
  int root = -1;
};

/// Collects, checks and groups the links and joints of `urdf`; what is merged or dropped goes to
/// info->left_out.
/// @throws UrdfError naming the link or joint at its line: two parents, two roots, a non-finite
///   origin, axis, limit, damping or mimic, a zero axis, a bad <inertial> (non-finite, negative
///   mass, numbers too large to compute with), a massless link between two moving joints.
UrdfTree BuildUrdfTree(const urdf::ModelInterface& urdf, const UrdfDocument& doc,
                       const UrdfOptions& options, UrdfInfo* info);

}  // namespace orthodyn::internal
