#include "urdf_conversion.h"

#include <fmt/format.h>

#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "orthodyn/core/body.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/io/urdf_error.h"
#include "orthodyn/joints/registry.h"
#include "urdf_pose.h"

namespace orthodyn::internal {
namespace {

class Converter {
 public:
  Converter(UrdfTree* tree, const UrdfDocument& doc, const JointRegistry& registry,
            ForcePath damping, UrdfInfo* info)
      : tree_(*tree), doc_(doc), registry_(registry), damping_(damping), info_(info) {}

  void Run(ModelBuilder* builder) {
    AddBodies(builder);
    AddFrames();
    AddJoints(builder);
    AddMimics(builder);
    SetJointList();
  }

 private:
  // ---- model pieces

  // A link whose own inertia is not physical is accepted when it is not what is simulated: when
  // it is welded to the world, or merged with other links that have mass into a body, which is
  // checked as a whole when it is built. A body of one link with mass is that link: Body's own
  // check speaks for it, and a warning here would say it twice.
  void WarnAboutNonPhysicalLinks(const TreeGroup& group) {
    std::vector<int> massive;
    for (int l : group.links) {
      if (tree_.links[static_cast<size_t>(l)].has_mass) massive.push_back(l);
    }
    if (group.kind == TreeGroup::Kind::kBody && massive.size() < 2) return;
    const std::string& root = tree_.links[static_cast<size_t>(group.root_link)].name;
    for (int l : massive) {
      const TreeLink& link = tree_.links[static_cast<size_t>(l)];
      if (link.moments.is_physical()) continue;
      const std::string what = link.moments.has_negative() ? "a negative principal moment"
                                                           : "the triangle inequality fails";
      const std::string joint =
          link.parent_joint >= 0
              ? fmt::format(" through fixed joint '{}'",
                            tree_.joints[static_cast<size_t>(link.parent_joint)].name)
              : std::string();
      const std::string fate =
          group.kind == TreeGroup::Kind::kWorld
              ? fmt::format("it is welded to the world{}, so its inertia is not simulated", joint)
              : fmt::format(
                    "it is merged{} into body '{}', whose inertia is physical and is what "
                    "is simulated",
                    joint, root);
      info_->warnings.push_back(
          fmt::format("{}: its inertia is not physical ({}: {}); accepted: {}",
                      doc_.Link(link.name), link.moments.ToString(), what, fate));
    }
  }

  // The world group's frame is the world's (a fixed base sits at the origin).
  void RecordWorldMass(const TreeGroup& group) {
    Vec3 first_moment = Vec3::Zero();
    for (int l : group.links) {
      const TreeLink& link = tree_.links[static_cast<size_t>(l)];
      if (!link.has_mass) continue;
      info_->world_mass += link.mass;
      first_moment += link.mass * (link.X_GL.leftCols<3>() * link.com + link.X_GL.col(3));
    }
    if (info_->world_mass > 0.0) info_->world_com = first_moment / info_->world_mass;
  }

  void AddBodies(ModelBuilder* builder) {
    for (TreeGroup& group : tree_.groups) {
      if (group.kind == TreeGroup::Kind::kWorld) {
        WarnAboutNonPhysicalLinks(group);
        RecordWorldMass(group);
      }
      if (group.kind != TreeGroup::Kind::kBody) continue;
      double mass = 0.0;
      Vec3 first_moment = Vec3::Zero();
      std::vector<std::string> merged;  // the links with mass, quoted
      for (int l : group.links) {
        const TreeLink& link = tree_.links[static_cast<size_t>(l)];
        if (!link.has_mass) continue;
        const Vec3 c = link.X_GL.leftCols<3>() * link.com + link.X_GL.col(3);
        mass += link.mass;
        first_moment += link.mass * c;
        merged.push_back(fmt::format("'{}'", link.name));
      }
      const Vec3 com = first_moment / mass;
      // parallel-axis theorem about the merged centre of mass, each link rotated into group axes
      Mat3 J = Mat3::Zero();
      for (int l : group.links) {
        const TreeLink& link = tree_.links[static_cast<size_t>(l)];
        if (!link.has_mass) continue;
        const Mat3 R = link.X_GL.leftCols<3>();
        const Vec3 d = R * link.com + link.X_GL.col(3) - com;
        J += R * link.J_G * R.transpose() +
             link.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
      }
      const std::string& name = tree_.links[static_cast<size_t>(group.root_link)].name;
      try {
        Body body(name, mass, com, J);
        for (const std::string& w : body.warnings()) {
          info_->warnings.push_back(fmt::format("{}: {}", doc_.LinkSource(name), w));
        }
        group.body = builder->AddBody(std::move(body));
      } catch (const UrdfError&) {
        throw;
      } catch (const ModelError& e) {
        if (merged.size() < 2) UrdfDocument::Fail(doc_.Link(name), BodyProblem(e, name));
        UrdfDocument::Fail(doc_.Link(name),
                           fmt::format("body '{}', merged from links {} across fixed joints, is "
                                       "not physical: {}",
                                       name, Join(merged, ", "), BodyProblem(e, name)));
      }
      WarnAboutNonPhysicalLinks(group);
      if (group.free) info_->free_bodies.push_back(group.body);
    }
  }

  void AddFrames() {
    for (const TreeLink& link : tree_.links) {
      const TreeGroup& group = tree_.groups[static_cast<size_t>(link.group)];
      if (group.kind == TreeGroup::Kind::kDropped) continue;
      info_->frames.push_back({link.name, group.body, link.X_GL});
    }
  }

  void AddJoints(ModelBuilder* builder) {
    for (TreeJoint& j : tree_.joints) {
      const urdf::Joint& joint = *j.joint;
      const TreeLink& parent = tree_.links[static_cast<size_t>(j.parent)];
      const TreeLink& child = tree_.links[static_cast<size_t>(j.child)];
      const TreeGroup& pg = tree_.groups[static_cast<size_t>(parent.group)];
      const TreeGroup& cg = tree_.groups[static_cast<size_t>(child.group)];
      if (cg.kind == TreeGroup::Kind::kDropped) continue;  // said in ClassifyGroups
      if (parent.group == child.group) {
        info_->left_out.push_back(fmt::format(
            "fixed joint '{}': link '{}' is merged into {}", j.name, child.name,
            pg.kind == TreeGroup::Kind::kWorld
                ? std::string("the world")
                : fmt::format("body '{}'", tree_.links[static_cast<size_t>(pg.root_link)].name)));
        continue;
      }
      if (joint.type == urdf::Joint::FLOATING) {
        info_->left_out.push_back(fmt::format(
            "floating joint '{}': no constraint; link '{}' is a free body (the JointSpace view "
            "does not apply)",
            j.name, child.name));
        continue;
      }
      JointSpec spec;
      spec.name = j.name;
      spec.source = doc_.JointSource(j.name);
      spec.bodies = {pg.body, cg.body};
      spec.X_PJ = Compose(parent.X_GL, j.X_PC);
      spec.X_CJ = Mat34::Identity();
      spec.axis = j.axis;
      switch (joint.type) {
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
          spec.type = "revolute";
          break;
        case urdf::Joint::PRISMATIC:
          spec.type = "prismatic";
          break;
        case urdf::Joint::PLANAR:
          spec.type = "planar";
          break;
        case urdf::Joint::FIXED:
          spec.type = "fixed";
          spec.axis = Vec3::UnitZ();
          break;
        default:
          UrdfDocument::Fail(doc_.Joint(j.name), "unknown joint type");
      }
      if (joint.limits && IsMovable(joint.type) && joint.type != urdf::Joint::PLANAR) {
        if (joint.type != urdf::Joint::CONTINUOUS) {
          spec.lower = {joint.limits->lower};
          spec.upper = {joint.limits->upper};
        }
        spec.effort_limit = {joint.limits->effort};
        spec.velocity_limit = {joint.limits->velocity};
      }
      try {
        std::unique_ptr<Joint> created = registry_.Create(spec);
        const int nv = created->num_velocities();
        j.model_joint = builder->AddJoint(std::move(created));
        if (joint.dynamics && joint.dynamics->damping > 0.0 && nv > 0) {
          builder->AddForceElement(std::make_unique<JointSpringDamper>(
              j.name + ".damping", j.model_joint, 0.0, joint.dynamics->damping,
              Eigen::VectorXd::Zero(nv), damping_));
        }
      } catch (const UrdfError&) {
        throw;
      } catch (const ModelError& e) {
        const std::string text = e.what();
        if (text.rfind(doc_.source(), 0) == 0) throw UrdfError(text);
        UrdfDocument::Fail(doc_.Joint(j.name), text);
      }
      if (joint.dynamics && joint.dynamics->friction > 0.0 && IsMovable(joint.type)) {
        info_->left_out.push_back(
            fmt::format("joint '{}': friction {} is recorded but not simulated", j.name,
                        joint.dynamics->friction));
      }
    }
  }

  void AddMimics(ModelBuilder* builder) {
    // the leader each follower names, checked; chains are allowed, cycles are not
    for (TreeJoint& j : tree_.joints) {
      if (!j.joint->mimic) continue;
      const std::string& leader_name = j.joint->mimic->joint_name;
      const auto it = tree_.joint_index.find(leader_name);
      if (it == tree_.joint_index.end()) {
        UrdfDocument::Fail(doc_.Joint(j.name),
                           fmt::format("<mimic> names the unknown joint '{}'", leader_name));
      }
      const TreeJoint& leader = tree_.joints[static_cast<size_t>(it->second)];
      if (&leader == &j) UrdfDocument::Fail(doc_.Joint(j.name), "<mimic> names the joint itself");
      if (!IsOneDof(j.joint->type) || !IsOneDof(leader.joint->type)) {
        UrdfDocument::Fail(
            doc_.Joint(j.name),
            fmt::format("<mimic> couples a {} joint to the {} joint '{}'; it needs two joints "
                        "with one coordinate (revolute, continuous, prismatic)",
                        TypeName(j.joint->type), TypeName(leader.joint->type), leader.name));
      }
    }
    for (TreeJoint& j : tree_.joints) {
      if (!j.joint->mimic) continue;
      std::vector<std::string> chain = {j.name};
      const TreeJoint* at = &j;
      while (at->joint->mimic) {
        const int next = tree_.joint_index.at(at->joint->mimic->joint_name);
        at = &tree_.joints[static_cast<size_t>(next)];
        if (at == &j) {
          chain.push_back(j.name);
          UrdfDocument::Fail(doc_.Joint(j.name), fmt::format("<mimic> elements form a cycle ({})",
                                                             Join(chain, " -> ")));
        }
        chain.push_back(at->name);
        // a cycle not through j: found from there
        if (chain.size() > tree_.joints.size() + 1) break;
      }
    }
    std::set<std::string> used;
    for (const TreeJoint& j : tree_.joints) used.insert(j.name);
    for (TreeJoint& j : tree_.joints) {
      if (!j.joint->mimic) continue;
      const urdf::JointMimic& mimic = *j.joint->mimic;
      const TreeJoint& leader =
          tree_.joints[static_cast<size_t>(tree_.joint_index.at(mimic.joint_name))];
      if (!j.model_joint.is_valid() || !leader.model_joint.is_valid()) {
        info_->left_out.push_back(fmt::format(
            "<mimic> of joint '{}' on joint '{}': one of them is left out, so is the coupling",
            j.name, leader.name));
        continue;
      }
      std::string name = j.name + ".mimic";
      while (!used.insert(name).second) name += "_";
      UrdfMimic record;
      record.follower = j.name;
      record.leader = leader.name;
      record.multiplier = mimic.multiplier;
      record.offset = mimic.offset;
      record.follower_joint = j.model_joint;
      record.leader_joint = leader.model_joint;
      JointSpec coupling;
      coupling.name = name;
      coupling.type = "coupling";
      coupling.source = doc_.JointSource(j.name);
      coupling.attributes = {{"follower", j.name},
                             {"leader", leader.name},
                             {"ratio", fmt::format("{}", mimic.multiplier)},
                             {"offset", fmt::format("{}", mimic.offset)}};
      try {
        record.coupling = builder->AddJoint(registry_.Create(coupling, *builder));
      } catch (const ModelError& e) {
        UrdfDocument::Fail(doc_.Joint(j.name), e.what());
      }
      followers_.insert(j.name);
      info_->mimics.push_back(record);
    }
  }

  void SetJointList() {
    for (const TreeJoint& j : tree_.joints) {
      if (!IsMovable(j.joint->type) || !j.model_joint.is_valid()) continue;
      if (followers_.count(j.name) > 0) continue;
      info_->joint_names.push_back(j.name);
      info_->joints.push_back(j.model_joint);
      info_->friction.push_back(j.joint->dynamics ? j.joint->dynamics->friction : 0.0);
    }
  }

  UrdfTree& tree_;
  const UrdfDocument& doc_;
  const JointRegistry& registry_;
  ForcePath damping_;
  UrdfInfo* info_;
  std::set<std::string> followers_;
};

}  // namespace

void AddUrdfTree(UrdfTree* tree, const UrdfDocument& doc, const JointRegistry& registry,
                 ForcePath damping, UrdfInfo* info, ModelBuilder* builder) {
  Converter(tree, doc, registry, damping, info).Run(builder);
}

}  // namespace orthodyn::internal
