#include "urdf_tree.h"

#include <fmt/format.h>

#include <set>
#include <utility>

#include "orthodyn/core/error.h"
#include "orthodyn/io/urdf_error.h"
#include "urdf_pose.h"

namespace orthodyn::internal {

bool IsMovable(int type) {
  return type == urdf::Joint::REVOLUTE || type == urdf::Joint::CONTINUOUS ||
         type == urdf::Joint::PRISMATIC || type == urdf::Joint::PLANAR;
}

bool IsOneDof(int type) {
  return type == urdf::Joint::REVOLUTE || type == urdf::Joint::CONTINUOUS ||
         type == urdf::Joint::PRISMATIC;
}

const char* TypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

// The message of a ModelError from Body(), without its "Body(): body 'x': " prefix.
std::string BodyProblem(const ModelError& e, const std::string& name) {
  const std::string prefix = fmt::format("Body(): body '{}': ", name);
  std::string text = e.what();
  if (text.rfind(prefix, 0) == 0) text.erase(0, prefix.size());
  return text;
}

namespace {

class TreeBuilder {
 public:
  TreeBuilder(const urdf::ModelInterface& urdf, const UrdfDocument& doc, const UrdfOptions& options,
              UrdfInfo* info)
      : urdf_(urdf), doc_(doc), options_(options), info_(info) {}

  UrdfTree Run() && {
    CollectLinks();
    CollectJoints();
    CheckTree();
    CheckInertias();
    FormGroups();
    ClassifyGroups();
    return std::move(tree_);
  }

 private:
  // ---- collection, in document order
  void CollectLinks() {
    std::set<std::string> seen;
    auto add = [&](const std::string& name) {
      auto it = urdf_.links_.find(name);
      if (it == urdf_.links_.end() || !seen.insert(name).second) return;
      TreeLink l;
      l.name = name;
      l.link = it->second;
      tree_.link_index[name] = static_cast<int>(tree_.links.size());
      tree_.links.push_back(std::move(l));
    };
    for (const std::string& name : doc_.link_order()) add(name);
    for (const auto& [name, link] : urdf_.links_) add(name);
  }

  void CollectJoints() {
    std::set<std::string> seen;
    auto add = [&](const std::string& name) {
      auto it = urdf_.joints_.find(name);
      if (it == urdf_.joints_.end() || !seen.insert(name).second) return;
      const urdf::JointConstSharedPtr& joint = it->second;
      TreeJoint j;
      j.name = name;
      j.joint = joint;
      const auto parent = tree_.link_index.find(joint->parent_link_name);
      const auto child = tree_.link_index.find(joint->child_link_name);
      if (parent == tree_.link_index.end()) {
        UrdfDocument::Fail(doc_.Joint(name), fmt::format("its parent link '{}' does not exist",
                                                         joint->parent_link_name));
      }
      if (child == tree_.link_index.end()) {
        UrdfDocument::Fail(doc_.Joint(name), fmt::format("its child link '{}' does not exist",
                                                         joint->child_link_name));
      }
      j.parent = parent->second;
      j.child = child->second;
      tree_.joint_index[name] = static_cast<int>(tree_.joints.size());
      tree_.joints.push_back(std::move(j));
    };
    for (const std::string& name : doc_.joint_order()) add(name);
    for (const auto& [name, joint] : urdf_.joints_) add(name);
  }

  // ---- what urdfdom does not check: two parents, non-finite numbers, zero axes (cycles are
  // rejected by UrdfDocument, before urdfdom sees them)
  void CheckTree() {
    // Two parents without a cycle (a diamond).
    for (size_t j = 0; j < tree_.joints.size(); ++j) {
      TreeLink& child = tree_.links[static_cast<size_t>(tree_.joints[j].child)];
      if (child.parent_joint >= 0) {
        UrdfDocument::Fail(
            doc_.Link(child.name),
            fmt::format("it is the child of two joints, '{}' and '{}'; a URDF must describe a "
                        "tree (a closed loop needs a scene file)",
                        tree_.joints[static_cast<size_t>(child.parent_joint)].name,
                        tree_.joints[j].name));
      }
      child.parent_joint = static_cast<int>(j);
      tree_.links[static_cast<size_t>(tree_.joints[j].parent)].child_joints.push_back(
          static_cast<int>(j));
    }
    tree_.root = -1;
    for (size_t l = 0; l < tree_.links.size(); ++l) {
      if (tree_.links[l].parent_joint >= 0) continue;
      if (tree_.root >= 0) {
        UrdfDocument::Fail(
            doc_.Link(tree_.links[static_cast<size_t>(tree_.root)].name),
            fmt::format("links '{}' and '{}' both have no parent joint; a URDF has one root",
                        tree_.links[static_cast<size_t>(tree_.root)].name, tree_.links[l].name));
      }
      tree_.root = static_cast<int>(l);
    }
    if (tree_.root < 0) UrdfDocument::Fail(doc_.Robot(), "it has no links");

    for (TreeJoint& j : tree_.joints) {
      const urdf::Joint& joint = *j.joint;
      const std::string label = doc_.Joint(j.name);
      if (!Finite(joint.parent_to_joint_origin_transform)) {
        UrdfDocument::Fail(label, fmt::format("<origin> is not finite ({})",
                                              Str(joint.parent_to_joint_origin_transform)));
      }
      j.X_PC = ToPose(joint.parent_to_joint_origin_transform);
      if (IsMovable(joint.type)) {
        if (!Finite(joint.axis)) {
          UrdfDocument::Fail(label,
                             fmt::format("<axis> is not finite (xyz '{}')", Str(joint.axis)));
        }
        j.axis = ToVec3(joint.axis);
        if (!(j.axis.norm() > 1e-12)) {
          UrdfDocument::Fail(label,
                             fmt::format("<axis> is zero (xyz '{}'); a {} joint needs a direction",
                                         Str(joint.axis), TypeName(joint.type)));
        }
        j.axis.normalize();
      }
      if (joint.dynamics) {
        const double d = joint.dynamics->damping, f = joint.dynamics->friction;
        if (!std::isfinite(d) || d < 0.0) {
          UrdfDocument::Fail(label,
                             fmt::format("<dynamics damping> must be finite and >= 0, got {}", d));
        }
        if (!std::isfinite(f) || f < 0.0) {
          UrdfDocument::Fail(label,
                             fmt::format("<dynamics friction> must be finite and >= 0, got {}", f));
        }
      }
      if (joint.limits) {
        const urdf::JointLimits& lim = *joint.limits;
        if (!std::isfinite(lim.lower) || !std::isfinite(lim.upper) || !std::isfinite(lim.effort) ||
            !std::isfinite(lim.velocity)) {
          UrdfDocument::Fail(
              label,
              fmt::format("<limit> is not finite (lower {}, upper {}, effort {}, velocity {})",
                          lim.lower, lim.upper, lim.effort, lim.velocity));
        }
      }
      if (joint.mimic) {
        if (!std::isfinite(joint.mimic->multiplier) || !std::isfinite(joint.mimic->offset)) {
          UrdfDocument::Fail(
              label, fmt::format("<mimic> multiplier and offset must be finite, got {} and {}",
                                 joint.mimic->multiplier, joint.mimic->offset));
        }
      }
    }
  }

  void CheckInertias() {
    for (TreeLink& l : tree_.links) {
      if (!l.link->inertial) continue;
      const urdf::Inertial& in = *l.link->inertial;
      const std::string label = doc_.Link(l.name);
      if (!Finite(in.origin)) {
        UrdfDocument::Fail(label,
                           fmt::format("<inertial><origin> is not finite ({})", Str(in.origin)));
      }
      Mat3 J_I;  // in the inertial frame
      J_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      if (!std::isfinite(in.mass) || !J_I.allFinite()) {
        UrdfDocument::Fail(
            label, fmt::format("<inertial> is not finite (mass {}, ixx {}, ixy {}, ixz {}, iyy {}, "
                               "iyz {}, izz {})",
                               in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz));
      }
      const Mat34 X_LI = ToPose(in.origin);
      const Mat3 R = X_LI.leftCols<3>();
      if (in.mass == 0.0) {
        if (!J_I.isZero(0.0)) {
          info_->left_out.push_back(fmt::format(
              "link '{}': <inertial> has mass 0; its inertia is ignored and the link is massless",
              l.name));
        }
        continue;
      }
      l.mass = in.mass;
      l.com = X_LI.col(3);
      l.J_G = R * J_I * R.transpose();
      // Bad numbers are an error whatever happens to the link. Its principal moments are only
      // recorded: a link fixed to another is simulated as part of their merged body, which is
      // what must be physical (the conversion checks it, and warns about the link).
      try {
        Body::ValidateMassProperties(l.name, l.mass, l.com, l.J_G);
      } catch (const ModelError& e) {
        UrdfDocument::Fail(label, BodyProblem(e, l.name));
      }
      l.moments = ComputePrincipalMoments(l.J_G);
      l.has_mass = true;
    }
  }

  // ---- links → groups (bodies): merging across fixed joints
  void FormGroups() {
    root_is_world_ =
        !options_.floating_base || tree_.links[static_cast<size_t>(tree_.root)].name == "world";
    NewGroup(tree_.root, -1, -1);
    // depth-first from the root, children in document order
    std::vector<int> stack = {tree_.root};
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      const TreeLink& parent = tree_.links[static_cast<size_t>(p)];
      const auto& kids = parent.child_joints;
      for (auto it = kids.rbegin(); it != kids.rend(); ++it) {
        TreeJoint& j = tree_.joints[static_cast<size_t>(*it)];
        TreeLink& child = tree_.links[static_cast<size_t>(j.child)];
        const int g = parent.group;
        if (j.joint->type == urdf::Joint::FIXED && MergesIntoParent(child, g)) {
          child.group = g;
          child.X_GL = Compose(parent.X_GL, j.X_PC);
          tree_.groups[static_cast<size_t>(g)].links.push_back(j.child);
          tree_.groups[static_cast<size_t>(g)].mass += child.mass;
        } else {
          NewGroup(j.child, *it, g);
        }
        stack.push_back(j.child);
      }
    }
  }

  bool MergesIntoParent(const TreeLink& child, int g) const {
    if (options_.merge_fixed || !child.has_mass) return true;
    const TreeGroup& group = tree_.groups[static_cast<size_t>(g)];
    if (group.mass == 0.0) return true;         // a massless group cannot be a body
    if (g == 0 && root_is_world_) return true;  // welded to the world: not an unknown
    return false;
  }

  void NewGroup(int link, int parent_joint, int parent_group) {
    TreeGroup g;
    g.root_link = link;
    g.parent_joint = parent_joint;
    g.parent_group = parent_group;
    g.links = {link};
    g.mass = tree_.links[static_cast<size_t>(link)].mass;
    const int index = static_cast<int>(tree_.groups.size());
    tree_.links[static_cast<size_t>(link)].group = index;
    tree_.links[static_cast<size_t>(link)].X_GL = Mat34::Identity();
    if (parent_group >= 0)
      tree_.groups[static_cast<size_t>(parent_group)].child_groups.push_back(index);
    tree_.groups.push_back(std::move(g));
  }

  void ClassifyGroups() {
    // groups are in depth-first order: children after parents
    for (size_t g = tree_.groups.size(); g-- > 0;) {
      TreeGroup& group = tree_.groups[g];
      group.subtree_mass = group.mass;
      for (int c : group.child_groups)
        group.subtree_mass += tree_.groups[static_cast<size_t>(c)].subtree_mass;
    }
    TreeGroup& root = tree_.groups[0];
    const std::string& root_name = tree_.links[static_cast<size_t>(tree_.root)].name;
    if (root_is_world_) {
      root.kind = TreeGroup::Kind::kWorld;
      if (options_.floating_base) {
        info_->left_out.push_back(fmt::format(
            "floating_base: the root link is named 'world', which in URDF means the world "
            "itself, so the robot stays welded to it"));
      }
    } else if (root.mass > 0.0) {
      root.kind = TreeGroup::Kind::kBody;
      root.free = true;
    } else {
      root.kind = TreeGroup::Kind::kWorld;
      info_->left_out.push_back(fmt::format(
          "floating_base: the root link '{}' has no mass (nor any link fixed to it), so it cannot "
          "be a free body; it is welded to the world",
          root_name));
    }
    for (size_t g = 1; g < tree_.groups.size(); ++g) {
      TreeGroup& group = tree_.groups[g];
      const TreeJoint& j = tree_.joints[static_cast<size_t>(group.parent_joint)];
      const TreeLink& link = tree_.links[static_cast<size_t>(group.root_link)];
      if (tree_.groups[static_cast<size_t>(group.parent_group)].kind == TreeGroup::Kind::kDropped) {
        group.kind = TreeGroup::Kind::kDropped;
        continue;
      }
      if (group.mass > 0.0) {
        group.kind = TreeGroup::Kind::kBody;
        group.free = j.joint->type == urdf::Joint::FLOATING;
        continue;
      }
      if (group.subtree_mass == 0.0) {
        group.kind = TreeGroup::Kind::kDropped;
        std::vector<std::string> names;
        CollectDroppedLinks(static_cast<int>(g), &names);
        info_->left_out.push_back(fmt::format(
            "{} joint '{}' moves only massless links ({}), which have no dynamics: the joint and "
            "the links are left out",
            TypeName(j.joint->type), j.name, Join(names, ", ")));
        continue;
      }
      // massless, moved by a joint, and carrying mass below: no body could hold the next joint
      std::string below;
      for (int c : group.child_groups) {
        const TreeGroup& child = tree_.groups[static_cast<size_t>(c)];
        if (child.subtree_mass > 0.0) {
          below = tree_.joints[static_cast<size_t>(child.parent_joint)].name;
          break;
        }
      }
      UrdfDocument::Fail(
          doc_.Link(link.name),
          fmt::format("it has no mass (no <inertial>, or mass 0, also after merging the links "
                      "fixed to it), but {} joint '{}' moves it and joint '{}' below it carries "
                      "mass; a massless link between two moving joints would be a body without "
                      "inertia. Give link '{}' an <inertial> with positive mass and inertia, or "
                      "make one of the two joints fixed",
                      TypeName(j.joint->type), j.name, below, link.name));
    }
  }

  void CollectDroppedLinks(int g, std::vector<std::string>* names) const {
    const TreeGroup& group = tree_.groups[static_cast<size_t>(g)];
    for (int l : group.links)
      names->push_back(fmt::format("'{}'", tree_.links[static_cast<size_t>(l)].name));
    for (int c : group.child_groups) CollectDroppedLinks(c, names);
  }

  const urdf::ModelInterface& urdf_;
  const UrdfDocument& doc_;
  const UrdfOptions& options_;
  UrdfInfo* info_;
  UrdfTree tree_;
  bool root_is_world_ = true;
};

}  // namespace

UrdfTree BuildUrdfTree(const urdf::ModelInterface& urdf, const UrdfDocument& doc,
                       const UrdfOptions& options, UrdfInfo* info) {
  return TreeBuilder(urdf, doc, options, info).Run();
}

}  // namespace orthodyn::internal
