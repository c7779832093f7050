#include "orthodyn/io/urdf_loader.h"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "console_capture.h"
#include "orthodyn/core/body.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/io/urdf_error.h"
#include "orthodyn/joints/registry.h"

namespace orthodyn {

UrdfModel::UrdfModel(Model built, UrdfInfo info)
    : UrdfInfo(std::move(info)), model(std::move(built)) {}

const UrdfFrame* UrdfInfo::FindFrame(std::string_view link) const {
  for (const UrdfFrame& f : frames) {
    if (f.name == link) return &f;
  }
  return nullptr;
}

namespace {

// ---------------------------------------------------------------------------------------------
// messages

[[noreturn]] void Fail(const std::string& source, const std::string& element,
                       const std::string& problem) {
  throw UrdfError(fmt::format("{}: {}: {}", source, element, problem));
}

std::string LinkLabel(const std::string& name) { return fmt::format("link '{}'", name); }
std::string JointLabel(const std::string& name) { return fmt::format("joint '{}'", name); }

std::string Join(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) out += separator;
    out += parts[i];
  }
  return out;
}

// The element urdfdom's messages talk about: "Joint [j] ...", "... for Link [a]", "link 'a' is not
// unique", "Two root links found: [a] and [b]" — the first "joint" or "link" (any case, optionally
// "s found:") followed by a bracketed or quoted name. A plain scan: std::regex is slow and, with
// GCC 12 and sanitizers, warns inside <functional>.
std::string ElementOfText(const std::string& text) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (size_t at = 0; at < lower.size(); ++at) {
    std::string kind;
    if (lower.compare(at, 5, "joint") == 0) kind = "joint";
    if (lower.compare(at, 4, "link") == 0) kind = "link";
    if (kind.empty()) continue;
    if (at > 0 && std::isalnum(static_cast<unsigned char>(lower[at - 1]))) continue;
    size_t p = at + kind.size();
    if (lower.compare(p, 8, "s found:") == 0) p += 8;
    while (p < lower.size() && lower[p] == ' ') ++p;
    if (p >= lower.size()) break;
    const char open = lower[p];
    const char close = open == '[' ? ']' : open;
    if (open != '[' && open != '\'' && open != '"') continue;
    const size_t end = text.find(close, p + 1);
    if (end == std::string::npos || end == p + 1) continue;
    return fmt::format("{} '{}'", kind, text.substr(p + 1, end - p - 1));
  }
  return {};
}

std::string ElementOfUrdfdomMessages(const std::vector<internal::ConsoleMessage>& messages) {
  for (const internal::ConsoleMessage& m : messages) {
    std::string element = ElementOfText(m.text);
    if (!element.empty()) return element;
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// small rigid-body helpers; X = [R | p]

Mat34 Compose(const Mat34& X_AB, const Mat34& X_BC) {
  Mat34 X_AC;
  X_AC.leftCols<3>() = X_AB.leftCols<3>() * X_BC.leftCols<3>();
  X_AC.col(3) = X_AB.leftCols<3>() * X_BC.col(3) + X_AB.col(3);
  return X_AC;
}

bool Finite(const urdf::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool Finite(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  return Finite(pose.position) && std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.z) &&
         std::isfinite(r.w);
}

std::string Str(const urdf::Vector3& v) { return fmt::format("{} {} {}", v.x, v.y, v.z); }

std::string Str(const urdf::Pose& pose) {
  return fmt::format("xyz '{}', rotation (x, y, z, w) = ({}, {}, {}, {})", Str(pose.position),
                     pose.rotation.x, pose.rotation.y, pose.rotation.z, pose.rotation.w);
}

Vec3 ToVec3(const urdf::Vector3& v) { return Vec3(v.x, v.y, v.z); }

// urdfdom keeps an origin's rpy as a quaternion; normalizing removes its last-bit error.
Mat34 ToPose(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  Mat34 X;
  X.leftCols<3>() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  X.col(3) = ToVec3(pose.position);
  return X;
}

// ---------------------------------------------------------------------------------------------
// the document: what urdfdom forgets (element order) and what it cannot say (where XML is broken)

struct Document {
  std::string robot_name;
  std::vector<std::string> joint_order, link_order;
};

// A directed cycle of parent → child joint edges: the joints on it in order, and the links it
// passes, first link repeated at the end.
struct Cycle {
  std::vector<int> joints, links;
};

// Depth-first along parent → child edges, iterative: a fuzzer may write deep trees.
std::optional<Cycle> FindCycle(int num_links, const std::vector<std::pair<int, int>>& edges) {
  std::vector<std::vector<int>> out(static_cast<size_t>(num_links));
  for (size_t j = 0; j < edges.size(); ++j) {
    out[static_cast<size_t>(edges[j].first)].push_back(static_cast<int>(j));
  }
  enum Color { kWhite, kGrey, kBlack };
  std::vector<Color> color(static_cast<size_t>(num_links), kWhite);
  std::vector<int> via(static_cast<size_t>(num_links), -1);  // the joint a grey link came through
  for (int start = 0; start < num_links; ++start) {
    if (color[static_cast<size_t>(start)] != kWhite) continue;
    std::vector<std::pair<int, size_t>> stack = {{start, 0}};
    color[static_cast<size_t>(start)] = kGrey;
    while (!stack.empty()) {
      auto& [l, next] = stack.back();
      const auto& from_l = out[static_cast<size_t>(l)];
      if (next == from_l.size()) {
        color[static_cast<size_t>(l)] = kBlack;
        stack.pop_back();
        continue;
      }
      const int j = from_l[next++];
      const int c = edges[static_cast<size_t>(j)].second;
      if (color[static_cast<size_t>(c)] == kGrey) {
        // the links from c down to l on the stack, the joints that entered them, then j
        Cycle cycle;
        size_t k0 = 0;
        while (stack[k0].first != c) ++k0;
        for (size_t k = k0; k < stack.size(); ++k) {
          cycle.links.push_back(stack[k].first);
          if (k > k0) cycle.joints.push_back(via[static_cast<size_t>(stack[k].first)]);
        }
        cycle.joints.push_back(j);
        cycle.links.push_back(c);
        return cycle;
      }
      if (color[static_cast<size_t>(c)] == kWhite) {
        color[static_cast<size_t>(c)] = kGrey;
        via[static_cast<size_t>(c)] = j;
        stack.emplace_back(c, 0);
      }
    }
  }
  return std::nullopt;
}

// urdfdom builds a cyclic file's tree before it notices, and its shared_ptr links then leak the
// whole model (also when it returns null, out of the caller's reach): cycles are refused first.
void RejectCycles(const TiXmlElement& robot, const std::string& source) {
  std::map<std::string, int> link_index;
  for (const TiXmlElement* e = robot.FirstChildElement("link"); e != nullptr;
       e = e->NextSiblingElement("link")) {
    if (const char* name = e->Attribute("name")) {
      link_index.emplace(name, static_cast<int>(link_index.size()));
    }
  }
  std::vector<std::string> link_names(link_index.size());
  for (const auto& [name, index] : link_index) link_names[static_cast<size_t>(index)] = name;
  std::vector<std::pair<int, int>> edges;
  std::vector<std::string> joint_names;
  auto link_of = [&](const TiXmlElement& joint, const char* role) {
    const TiXmlElement* e = joint.FirstChildElement(role);
    const char* name = e != nullptr ? e->Attribute("link") : nullptr;
    if (name == nullptr) return -1;
    const auto it = link_index.find(name);
    return it == link_index.end() ? -1 : it->second;
  };
  for (const TiXmlElement* e = robot.FirstChildElement("joint"); e != nullptr;
       e = e->NextSiblingElement("joint")) {
    const char* name = e->Attribute("name");
    const int parent = link_of(*e, "parent"), child = link_of(*e, "child");
    if (name == nullptr || parent < 0 || child < 0) continue;  // urdfdom says what is missing
    edges.emplace_back(parent, child);
    joint_names.emplace_back(name);
  }
  const std::optional<Cycle> cycle = FindCycle(static_cast<int>(link_names.size()), edges);
  if (!cycle) return;
  std::vector<std::string> quoted, path;
  for (const int j : cycle->joints) {
    quoted.push_back(fmt::format("'{}'", joint_names[static_cast<size_t>(j)]));
  }
  for (const int l : cycle->links) path.push_back(link_names[static_cast<size_t>(l)]);
  Fail(source, JointLabel(joint_names[static_cast<size_t>(cycle->joints.back())]),
       fmt::format("the joints {} form a cycle (links {}); a URDF must describe a tree (a closed "
                   "loop needs a scene file)",
                   Join(quoted, ", "), Join(path, " -> ")));
}

Document ReadDocument(const std::string& xml, const std::string& source) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    throw UrdfError(fmt::format("{}:{}:{}: malformed XML: {}", source, doc.ErrorRow(),
                                doc.ErrorCol(), doc.ErrorDesc()));
  }
  Document out;
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return out;  // urdfdom says what is missing
  if (const char* name = robot->Attribute("name")) out.robot_name = name;
  RejectCycles(*robot, source);
  for (const TiXmlElement* e = robot->FirstChildElement(); e != nullptr;
       e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (name == nullptr) continue;
    if (e->ValueStr() == "joint") out.joint_order.emplace_back(name);
    if (e->ValueStr() == "link") out.link_order.emplace_back(name);
  }
  return out;
}

// urdfdom links its tree with shared_ptrs (child_links, child_joints, parent_joint): a cyclic file
// makes a reference cycle that would leak the model. Cutting the links frees it.
void Unlink(urdf::ModelInterface* model) {
  for (auto& [name, link] : model->links_) {
    link->child_links.clear();
    link->child_joints.clear();
    link->parent_joint.reset();
  }
  model->root_link_.reset();
}

struct UnlinkOnExit {
  urdf::ModelInterface* model;
  ~UnlinkOnExit() { Unlink(model); }
};

urdf::ModelInterfaceSharedPtr ParseWithUrdfdom(const std::string& xml, const std::string& source,
                                               const Document& doc,
                                               std::vector<std::string>* warnings) {
  urdf::ModelInterfaceSharedPtr model;
  std::vector<internal::ConsoleMessage> messages;
  std::string exception_text;
  {
    internal::ConsoleCapture capture;
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      exception_text = e.what();
    }
    messages = capture.messages();
  }
  std::vector<std::string> errors;
  for (const internal::ConsoleMessage& m : messages) {
    if (m.level == internal::ConsoleMessage::Level::kError) {
      errors.push_back(m.text);
    } else if (m.level == internal::ConsoleMessage::Level::kWarn) {
      warnings->push_back(fmt::format("{}: urdfdom: {}", source, m.text));
    }
  }
  if (!exception_text.empty()) errors.push_back(exception_text);
  // urdfdom reports some failures (an unreadable <inertial>) only on the console and still
  // returns a model, with the link's mass silently 0; every error is fatal here.
  if (model != nullptr && errors.empty()) return model;
  if (model != nullptr) Unlink(model.get());
  std::string element = ElementOfUrdfdomMessages(messages);
  if (element.empty()) {
    element = doc.robot_name.empty() ? "robot" : fmt::format("robot '{}'", doc.robot_name);
  }
  if (errors.empty()) errors.push_back("the model could not be parsed (no reason given)");
  Fail(source, element, "urdfdom: " + Join(errors, "; "));
}

// ---------------------------------------------------------------------------------------------
// the tree of links and joints, checked

struct LinkData {
  std::string name;
  urdf::LinkConstSharedPtr link;
  int parent_joint = -1;          // index into Tree::joints
  std::vector<int> child_joints;  // in document order
  bool has_mass = false;
  double mass = 0.0;
  Vec3 com = Vec3::Zero();  // in the link frame
  Mat3 J_G = Mat3::Zero();  // about the centre of mass, link axes
  int group = -1;
  Mat34 X_GL = Mat34::Identity();  // the link in its group's frame (the group's root link)
};

struct JointData {
  std::string name;
  urdf::JointConstSharedPtr joint;
  int parent = -1, child = -1;  // link indices
  Mat34 X_PC = Mat34::Identity();
  Vec3 axis = Vec3::UnitX();
  JointIndex model_joint;  // when it became a model joint
  JointSpec spec;          // its spec, kept for the mimic couplings' private copies
};

struct Group {
  enum class Kind { kWorld, kBody, kDropped };
  int root_link = -1;
  int parent_joint = -1;  // the joint that attaches it; -1 for the root group
  int parent_group = -1;
  std::vector<int> links;
  std::vector<int> child_groups;
  double mass = 0.0;          // its own links
  double subtree_mass = 0.0;  // with every group below
  Kind kind = Kind::kBody;
  bool free = false;  // a body without a tree joint
  BodyIndex body = kWorld;
};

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

class Converter {
 public:
  Converter(const urdf::ModelInterface& urdf, const Document& doc, std::string source,
            const JointRegistry& registry, const UrdfOptions& options, UrdfInfo* info)
      : urdf_(urdf),
        doc_(doc),
        source_(std::move(source)),
        registry_(registry),
        options_(options),
        info_(info) {}

  void Run(ModelBuilder* builder) {
    CollectLinks();
    CollectJoints();
    CheckTree();
    CheckInertias();
    FormGroups();
    ClassifyGroups();
    AddBodies(builder);
    AddFrames();
    AddJoints(builder);
    AddMimics(builder);
    SetJointList();
  }

 private:
  // ---- collection, in document order
  void CollectLinks() {
    std::set<std::string> seen;
    auto add = [&](const std::string& name) {
      auto it = urdf_.links_.find(name);
      if (it == urdf_.links_.end() || !seen.insert(name).second) return;
      LinkData l;
      l.name = name;
      l.link = it->second;
      link_index_[name] = static_cast<int>(links_.size());
      links_.push_back(std::move(l));
    };
    for (const std::string& name : doc_.link_order) add(name);
    for (const auto& [name, link] : urdf_.links_) add(name);
  }

  void CollectJoints() {
    std::set<std::string> seen;
    auto add = [&](const std::string& name) {
      auto it = urdf_.joints_.find(name);
      if (it == urdf_.joints_.end() || !seen.insert(name).second) return;
      const urdf::JointConstSharedPtr& joint = it->second;
      JointData j;
      j.name = name;
      j.joint = joint;
      const auto parent = link_index_.find(joint->parent_link_name);
      const auto child = link_index_.find(joint->child_link_name);
      if (parent == link_index_.end()) {
        Fail(source_, JointLabel(name),
             fmt::format("its parent link '{}' does not exist", joint->parent_link_name));
      }
      if (child == link_index_.end()) {
        Fail(source_, JointLabel(name),
             fmt::format("its child link '{}' does not exist", joint->child_link_name));
      }
      j.parent = parent->second;
      j.child = child->second;
      joint_index_[name] = static_cast<int>(joints_.size());
      joints_.push_back(std::move(j));
    };
    for (const std::string& name : doc_.joint_order) add(name);
    for (const auto& [name, joint] : urdf_.joints_) add(name);
  }

  // ---- what urdfdom does not check: two parents, non-finite numbers, zero axes (cycles are
  // rejected by ReadDocument, before urdfdom sees them)
  void CheckTree() {
    // Two parents without a cycle (a diamond).
    for (size_t j = 0; j < joints_.size(); ++j) {
      LinkData& child = links_[static_cast<size_t>(joints_[j].child)];
      if (child.parent_joint >= 0) {
        Fail(source_, LinkLabel(child.name),
             fmt::format("it is the child of two joints, '{}' and '{}'; a URDF must describe a "
                         "tree (a closed loop needs a scene file)",
                         joints_[static_cast<size_t>(child.parent_joint)].name, joints_[j].name));
      }
      child.parent_joint = static_cast<int>(j);
      links_[static_cast<size_t>(joints_[j].parent)].child_joints.push_back(static_cast<int>(j));
    }
    root_ = -1;
    for (size_t l = 0; l < links_.size(); ++l) {
      if (links_[l].parent_joint >= 0) continue;
      if (root_ >= 0) {
        Fail(source_, LinkLabel(links_[static_cast<size_t>(root_)].name),
             fmt::format("links '{}' and '{}' both have no parent joint; a URDF has one root",
                         links_[static_cast<size_t>(root_)].name, links_[l].name));
      }
      root_ = static_cast<int>(l);
    }
    if (root_ < 0) Fail(source_, "robot", "it has no links");

    for (JointData& j : joints_) {
      const urdf::Joint& joint = *j.joint;
      const std::string label = JointLabel(j.name);
      if (!Finite(joint.parent_to_joint_origin_transform)) {
        Fail(source_, label,
             fmt::format("<origin> is not finite ({})",
                         Str(joint.parent_to_joint_origin_transform)));
      }
      j.X_PC = ToPose(joint.parent_to_joint_origin_transform);
      if (IsMovable(joint.type)) {
        if (!Finite(joint.axis)) {
          Fail(source_, label, fmt::format("<axis> is not finite (xyz '{}')", Str(joint.axis)));
        }
        j.axis = ToVec3(joint.axis);
        if (!(j.axis.norm() > 1e-12)) {
          Fail(source_, label,
               fmt::format("<axis> is zero (xyz '{}'); a {} joint needs a direction",
                           Str(joint.axis), TypeName(joint.type)));
        }
        j.axis.normalize();
      }
      if (joint.dynamics) {
        const double d = joint.dynamics->damping, f = joint.dynamics->friction;
        if (!std::isfinite(d) || d < 0.0) {
          Fail(source_, label,
               fmt::format("<dynamics damping> must be finite and >= 0, got {}", d));
        }
        if (!std::isfinite(f) || f < 0.0) {
          Fail(source_, label,
               fmt::format("<dynamics friction> must be finite and >= 0, got {}", f));
        }
      }
      if (joint.limits) {
        const urdf::JointLimits& lim = *joint.limits;
        if (!std::isfinite(lim.lower) || !std::isfinite(lim.upper) || !std::isfinite(lim.effort) ||
            !std::isfinite(lim.velocity)) {
          Fail(source_, label,
               fmt::format("<limit> is not finite (lower {}, upper {}, effort {}, velocity {})",
                           lim.lower, lim.upper, lim.effort, lim.velocity));
        }
      }
      if (joint.mimic) {
        if (!std::isfinite(joint.mimic->multiplier) || !std::isfinite(joint.mimic->offset)) {
          Fail(source_, label,
               fmt::format("<mimic> multiplier and offset must be finite, got {} and {}",
                           joint.mimic->multiplier, joint.mimic->offset));
        }
      }
    }
  }

  void CheckInertias() {
    for (LinkData& l : links_) {
      if (!l.link->inertial) continue;
      const urdf::Inertial& in = *l.link->inertial;
      const std::string label = LinkLabel(l.name);
      if (!Finite(in.origin)) {
        Fail(source_, label, fmt::format("<inertial><origin> is not finite ({})", Str(in.origin)));
      }
      Mat3 J_I;  // in the inertial frame
      J_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      if (!std::isfinite(in.mass) || !J_I.allFinite()) {
        Fail(source_, label,
             fmt::format("<inertial> is not finite (mass {}, ixx {}, ixy {}, ixz {}, iyy {}, "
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
      try {
        (void)Body(l.name, l.mass, l.com, l.J_G);  // validation only: the Body may be merged
      } catch (const ModelError& e) {
        Fail(source_, label, BodyProblem(e, l.name));
      }
      l.has_mass = true;
    }
  }

  // ---- links → groups (bodies): merging across fixed joints
  void FormGroups() {
    root_is_world_ = !options_.floating_base || links_[static_cast<size_t>(root_)].name == "world";
    NewGroup(root_, -1, -1);
    // depth-first from the root, children in document order
    std::vector<int> stack = {root_};
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      const LinkData& parent = links_[static_cast<size_t>(p)];
      const auto& kids = parent.child_joints;
      for (auto it = kids.rbegin(); it != kids.rend(); ++it) {
        JointData& j = joints_[static_cast<size_t>(*it)];
        LinkData& child = links_[static_cast<size_t>(j.child)];
        const int g = parent.group;
        if (j.joint->type == urdf::Joint::FIXED && MergesIntoParent(child, g)) {
          child.group = g;
          child.X_GL = Compose(parent.X_GL, j.X_PC);
          groups_[static_cast<size_t>(g)].links.push_back(j.child);
          groups_[static_cast<size_t>(g)].mass += child.mass;
        } else {
          NewGroup(j.child, *it, g);
        }
        stack.push_back(j.child);
      }
    }
  }

  bool MergesIntoParent(const LinkData& child, int g) const {
    if (options_.merge_fixed || !child.has_mass) return true;
    const Group& group = groups_[static_cast<size_t>(g)];
    if (group.mass == 0.0) return true;         // a massless group cannot be a body
    if (g == 0 && root_is_world_) return true;  // welded to the world: not an unknown
    return false;
  }

  void NewGroup(int link, int parent_joint, int parent_group) {
    Group g;
    g.root_link = link;
    g.parent_joint = parent_joint;
    g.parent_group = parent_group;
    g.links = {link};
    g.mass = links_[static_cast<size_t>(link)].mass;
    const int index = static_cast<int>(groups_.size());
    links_[static_cast<size_t>(link)].group = index;
    links_[static_cast<size_t>(link)].X_GL = Mat34::Identity();
    if (parent_group >= 0) groups_[static_cast<size_t>(parent_group)].child_groups.push_back(index);
    groups_.push_back(std::move(g));
  }

  void ClassifyGroups() {
    // groups are in depth-first order: children after parents
    for (size_t g = groups_.size(); g-- > 0;) {
      Group& group = groups_[g];
      group.subtree_mass = group.mass;
      for (int c : group.child_groups)
        group.subtree_mass += groups_[static_cast<size_t>(c)].subtree_mass;
    }
    Group& root = groups_[0];
    const std::string& root_name = links_[static_cast<size_t>(root_)].name;
    if (root_is_world_) {
      root.kind = Group::Kind::kWorld;
      if (options_.floating_base) {
        info_->left_out.push_back(fmt::format(
            "floating_base: the root link is named 'world', which in URDF means the world "
            "itself, so the robot stays welded to it"));
      }
    } else if (root.mass > 0.0) {
      root.kind = Group::Kind::kBody;
      root.free = true;
    } else {
      root.kind = Group::Kind::kWorld;
      info_->left_out.push_back(fmt::format(
          "floating_base: the root link '{}' has no mass (nor any link fixed to it), so it cannot "
          "be a free body; it is welded to the world",
          root_name));
    }
    for (size_t g = 1; g < groups_.size(); ++g) {
      Group& group = groups_[g];
      const JointData& j = joints_[static_cast<size_t>(group.parent_joint)];
      const LinkData& link = links_[static_cast<size_t>(group.root_link)];
      if (groups_[static_cast<size_t>(group.parent_group)].kind == Group::Kind::kDropped) {
        group.kind = Group::Kind::kDropped;
        continue;
      }
      if (group.mass > 0.0) {
        group.kind = Group::Kind::kBody;
        group.free = j.joint->type == urdf::Joint::FLOATING;
        continue;
      }
      if (group.subtree_mass == 0.0) {
        group.kind = Group::Kind::kDropped;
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
        const Group& child = groups_[static_cast<size_t>(c)];
        if (child.subtree_mass > 0.0) {
          below = joints_[static_cast<size_t>(child.parent_joint)].name;
          break;
        }
      }
      Fail(source_, LinkLabel(link.name),
           fmt::format("it has no mass (no <inertial>, or mass 0, also after merging the links "
                       "fixed to it), but {} joint '{}' moves it and joint '{}' below it carries "
                       "mass; a massless link between two moving joints would be a body without "
                       "inertia. Give link '{}' an <inertial> with positive mass and inertia, or "
                       "make one of the two joints fixed",
                       TypeName(j.joint->type), j.name, below, link.name));
    }
  }

  void CollectDroppedLinks(int g, std::vector<std::string>* names) const {
    const Group& group = groups_[static_cast<size_t>(g)];
    for (int l : group.links)
      names->push_back(fmt::format("'{}'", links_[static_cast<size_t>(l)].name));
    for (int c : group.child_groups) CollectDroppedLinks(c, names);
  }

  // ---- model pieces
  void AddBodies(ModelBuilder* builder) {
    for (Group& group : groups_) {
      if (group.kind != Group::Kind::kBody) continue;
      double mass = 0.0;
      Vec3 first_moment = Vec3::Zero();
      for (int l : group.links) {
        const LinkData& link = links_[static_cast<size_t>(l)];
        if (!link.has_mass) continue;
        const Vec3 c = link.X_GL.leftCols<3>() * link.com + link.X_GL.col(3);
        mass += link.mass;
        first_moment += link.mass * c;
      }
      const Vec3 com = first_moment / mass;
      // parallel-axis theorem about the merged centre of mass, each link rotated into group axes
      Mat3 J = Mat3::Zero();
      for (int l : group.links) {
        const LinkData& link = links_[static_cast<size_t>(l)];
        if (!link.has_mass) continue;
        const Mat3 R = link.X_GL.leftCols<3>();
        const Vec3 d = R * link.com + link.X_GL.col(3) - com;
        J += R * link.J_G * R.transpose() +
             link.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
      }
      const std::string& name = links_[static_cast<size_t>(group.root_link)].name;
      try {
        Body body(name, mass, com, J);
        for (const std::string& w : body.warnings()) {
          info_->warnings.push_back(fmt::format("{}: {}", source_, w));
        }
        group.body = builder->AddBody(std::move(body));
      } catch (const UrdfError&) {
        throw;
      } catch (const ModelError& e) {
        Fail(source_, LinkLabel(name), BodyProblem(e, name));
      }
      if (group.free) info_->free_bodies.push_back(group.body);
    }
  }

  void AddFrames() {
    for (const LinkData& link : links_) {
      const Group& group = groups_[static_cast<size_t>(link.group)];
      if (group.kind == Group::Kind::kDropped) continue;
      info_->frames.push_back({link.name, group.body, link.X_GL});
    }
  }

  void AddJoints(ModelBuilder* builder) {
    for (JointData& j : joints_) {
      const urdf::Joint& joint = *j.joint;
      const LinkData& parent = links_[static_cast<size_t>(j.parent)];
      const LinkData& child = links_[static_cast<size_t>(j.child)];
      const Group& pg = groups_[static_cast<size_t>(parent.group)];
      const Group& cg = groups_[static_cast<size_t>(child.group)];
      if (cg.kind == Group::Kind::kDropped) continue;  // said in ClassifyGroups
      if (parent.group == child.group) {
        info_->left_out.push_back(fmt::format(
            "fixed joint '{}': link '{}' is merged into {}", j.name, child.name,
            pg.kind == Group::Kind::kWorld
                ? std::string("the world")
                : fmt::format("body '{}'", links_[static_cast<size_t>(pg.root_link)].name)));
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
      spec.source = source_;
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
          Fail(source_, JointLabel(j.name), "unknown joint type");
      }
      if (joint.limits && IsMovable(joint.type) && joint.type != urdf::Joint::PLANAR) {
        if (joint.type != urdf::Joint::CONTINUOUS) {
          spec.lower = {joint.limits->lower};
          spec.upper = {joint.limits->upper};
        }
        spec.effort_limit = {joint.limits->effort};
        spec.velocity_limit = {joint.limits->velocity};
      }
      j.spec = spec;
      try {
        std::unique_ptr<Joint> created = registry_.Create(spec);
        const int nv = created->num_velocities();
        j.model_joint = builder->AddJoint(std::move(created));
        if (joint.dynamics && joint.dynamics->damping > 0.0 && nv > 0) {
          builder->AddForceElement(std::make_unique<JointSpringDamper>(
              j.name + ".damping", j.model_joint, 0.0, joint.dynamics->damping,
              Eigen::VectorXd::Zero(nv)));
        }
      } catch (const UrdfError&) {
        throw;
      } catch (const ModelError& e) {
        const std::string text = e.what();
        if (text.rfind(source_, 0) == 0) throw UrdfError(text);
        Fail(source_, JointLabel(j.name), text);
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
    for (JointData& j : joints_) {
      if (!j.joint->mimic) continue;
      const std::string& leader_name = j.joint->mimic->joint_name;
      const auto it = joint_index_.find(leader_name);
      if (it == joint_index_.end()) {
        Fail(source_, JointLabel(j.name),
             fmt::format("<mimic> names the unknown joint '{}'", leader_name));
      }
      const JointData& leader = joints_[static_cast<size_t>(it->second)];
      if (&leader == &j) Fail(source_, JointLabel(j.name), "<mimic> names the joint itself");
      if (!IsOneDof(j.joint->type) || !IsOneDof(leader.joint->type)) {
        Fail(source_, JointLabel(j.name),
             fmt::format("<mimic> couples a {} joint to the {} joint '{}'; it needs two joints "
                         "with one coordinate (revolute, continuous, prismatic)",
                         TypeName(j.joint->type), TypeName(leader.joint->type), leader.name));
      }
    }
    for (JointData& j : joints_) {
      if (!j.joint->mimic) continue;
      std::vector<std::string> chain = {j.name};
      const JointData* at = &j;
      while (at->joint->mimic) {
        at = &joints_[static_cast<size_t>(joint_index_.at(at->joint->mimic->joint_name))];
        if (at == &j) {
          chain.push_back(j.name);
          Fail(source_, JointLabel(j.name),
               fmt::format("<mimic> elements form a cycle ({})", Join(chain, " -> ")));
        }
        chain.push_back(at->name);
        if (chain.size() > joints_.size() + 1) break;  // a cycle not through j: found from there
      }
    }
    std::set<std::string> used;
    for (const JointData& j : joints_) used.insert(j.name);
    for (JointData& j : joints_) {
      if (!j.joint->mimic) continue;
      const urdf::JointMimic& mimic = *j.joint->mimic;
      const JointData& leader = joints_[static_cast<size_t>(joint_index_.at(mimic.joint_name))];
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
      coupling.source = source_;
      coupling.attributes = {{"follower", j.name},
                             {"leader", leader.name},
                             {"ratio", fmt::format("{}", mimic.multiplier)},
                             {"offset", fmt::format("{}", mimic.offset)}};
      try {
        record.coupling = builder->AddJoint(registry_.Create(coupling, *builder));
      } catch (const ModelError& e) {
        Fail(source_, JointLabel(j.name), e.what());
      }
      followers_.insert(j.name);
      info_->mimics.push_back(record);
    }
  }

  void SetJointList() {
    for (const JointData& j : joints_) {
      if (!IsMovable(j.joint->type) || !j.model_joint.is_valid()) continue;
      if (followers_.count(j.name) > 0) continue;
      info_->joint_names.push_back(j.name);
      info_->joints.push_back(j.model_joint);
      info_->friction.push_back(j.joint->dynamics ? j.joint->dynamics->friction : 0.0);
    }
  }

  const urdf::ModelInterface& urdf_;
  const Document& doc_;
  std::string source_;
  const JointRegistry& registry_;
  const UrdfOptions& options_;
  UrdfInfo* info_;

  std::vector<LinkData> links_;
  std::vector<JointData> joints_;
  std::map<std::string, int> link_index_, joint_index_;
  std::vector<Group> groups_;
  std::set<std::string> followers_;
  int root_ = -1;
  bool root_is_world_ = true;
};

std::string ReadFile(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw UrdfError(fmt::format("{}: cannot be read: no such file", name));
  }
  if (std::filesystem::is_directory(status)) {
    throw UrdfError(fmt::format("{}: cannot be read: it is a directory", name));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw UrdfError(fmt::format("{}: cannot be read: {}", name, std::strerror(errno)));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw UrdfError(fmt::format("{}: cannot be read: {}", name, std::strerror(errno)));
  return text.str();
}

}  // namespace

UrdfInfo AddUrdfString(const std::string& xml, const JointRegistry& registry,
                       const UrdfOptions& options, std::string_view source_name,
                       ModelBuilder* builder) {
  ORTHODYN_DEMAND(builder != nullptr);
  const std::string source(source_name);
  UrdfInfo info;
  info.source = source;
  const Document doc = ReadDocument(xml, source);
  const urdf::ModelInterfaceSharedPtr urdf = ParseWithUrdfdom(xml, source, doc, &info.warnings);
  const UnlinkOnExit unlink{urdf.get()};
  info.robot_name = urdf->getName();
  Converter(*urdf, doc, source, registry, options, &info).Run(builder);
  return info;
}

UrdfInfo AddUrdfFile(const std::filesystem::path& path, const JointRegistry& registry,
                     const UrdfOptions& options, ModelBuilder* builder) {
  return AddUrdfString(ReadFile(path), registry, options, path.string(), builder);
}

UrdfModel LoadUrdfString(const std::string& xml, const JointRegistry& registry,
                         const UrdfOptions& options, std::string_view source_name) {
  ModelBuilder builder;
  UrdfInfo info = AddUrdfString(xml, registry, options, source_name, &builder);
  try {
    builder.SetGravity(options.gravity);
  } catch (const ModelError& e) {
    throw UrdfError(fmt::format("{}: UrdfOptions: {}", info.source, e.what()));
  }
  if (builder.num_bodies() == 0) {
    throw UrdfError(fmt::format(
        "{}: robot '{}': no body is left to simulate (every link is part of the world or "
        "massless)",
        info.source, info.robot_name));
  }
  return UrdfModel(std::move(builder).Build(), std::move(info));
}

UrdfModel LoadUrdfFile(const std::filesystem::path& path, const JointRegistry& registry,
                       const UrdfOptions& options) {
  return LoadUrdfString(ReadFile(path), registry, options, path.string());
}

}  // namespace orthodyn
