#include "urdf_document.h"

#include <fmt/format.h>
#include <tinyxml.h>

#include <algorithm>
#include <cctype>
#include <optional>
#include <utility>

#include "console_capture.h"
#include "orthodyn/io/urdf_error.h"

namespace orthodyn::internal {

std::string Join(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) out += separator;
    out += parts[i];
  }
  return out;
}

namespace {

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
void RejectCycles(const TiXmlElement& robot, const UrdfDocument& doc) {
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
  UrdfDocument::Fail(
      doc.Joint(joint_names[static_cast<size_t>(cycle->joints.back())]),
      fmt::format("the joints {} form a cycle (links {}); a URDF must describe a tree (a closed "
                  "loop needs a scene file)",
                  Join(quoted, ", "), Join(path, " -> ")));
}

// An element urdfdom's messages talk about: "Joint [j] ...", "... for Link [a]", "link 'a' is not
// unique", "Two root links found: [a] and [b]" — the first "joint" or "link" (any case, optionally
// "s found:") followed by a bracketed or quoted name. A plain scan: std::regex is slow and, with
// GCC 12 and sanitizers, warns inside <functional>.
struct NamedElement {
  std::string kind, name;  // kind "joint" or "link"; empty when none is named
};

NamedElement ElementOfText(const std::string& text) {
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
    return {kind, text.substr(p + 1, end - p - 1)};
  }
  return {};
}

std::string ElementOfUrdfdomMessages(const std::vector<ConsoleMessage>& messages,
                                     const UrdfDocument& doc) {
  for (const ConsoleMessage& m : messages) {
    const NamedElement element = ElementOfText(m.text);
    if (element.kind == "joint") return doc.Joint(element.name);
    if (element.kind == "link") return doc.Link(element.name);
  }
  return doc.Robot();
}

void Unlink(urdf::ModelInterface* model) {
  for (auto& [name, link] : model->links_) {
    link->child_links.clear();
    link->child_joints.clear();
    link->parent_joint.reset();
  }
  model->root_link_.reset();
}

}  // namespace

UrdfDocument::UrdfDocument(const std::string& xml, std::string source)
    : source_(std::move(source)) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    throw UrdfError(fmt::format("{}:{}:{}: malformed XML: {}", source_, doc.ErrorRow(),
                                doc.ErrorCol(), doc.ErrorDesc()));
  }
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return;  // urdfdom says what is missing
  if (const char* name = robot->Attribute("name")) robot_name_ = name;
  robot_line_ = robot->Row();
  // The lines first: the cycle check names a joint.
  for (const TiXmlElement* e = robot->FirstChildElement(); e != nullptr;
       e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (name == nullptr) continue;
    if (e->ValueStr() == "joint" && joint_line_.emplace(name, e->Row()).second) {
      joint_order_.emplace_back(name);
    }
    if (e->ValueStr() == "link" && link_line_.emplace(name, e->Row()).second) {
      link_order_.emplace_back(name);
    }
  }
  RejectCycles(*robot, *this);
}

std::string UrdfDocument::SourceAt(const std::map<std::string, int, std::less<>>& lines,
                                   std::string_view name) const {
  const auto it = lines.find(name);
  if (it == lines.end() || it->second <= 0) return source_;
  return fmt::format("{}:{}", source_, it->second);
}

std::string UrdfDocument::LinkSource(std::string_view name) const {
  return SourceAt(link_line_, name);
}

std::string UrdfDocument::JointSource(std::string_view name) const {
  return SourceAt(joint_line_, name);
}

std::string UrdfDocument::Link(std::string_view name) const {
  return fmt::format("{}: link '{}'", LinkSource(name), name);
}

std::string UrdfDocument::Joint(std::string_view name) const {
  return fmt::format("{}: joint '{}'", JointSource(name), name);
}

std::string UrdfDocument::Robot() const {
  const std::string where = robot_line_ > 0 ? fmt::format("{}:{}", source_, robot_line_) : source_;
  return robot_name_.empty() ? fmt::format("{}: robot", where)
                             : fmt::format("{}: robot '{}'", where, robot_name_);
}

void UrdfDocument::Fail(const std::string& element, const std::string& problem) {
  throw UrdfError(fmt::format("{}: {}", element, problem));
}

UnlinkOnExit::~UnlinkOnExit() {
  if (model != nullptr) Unlink(model);
}

urdf::ModelInterfaceSharedPtr ParseWithUrdfdom(const std::string& xml, const UrdfDocument& doc,
                                               std::vector<std::string>* warnings) {
  urdf::ModelInterfaceSharedPtr model;
  std::vector<ConsoleMessage> messages;
  std::string exception_text;
  {
    ConsoleCapture capture;
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      exception_text = e.what();
    }
    messages = capture.messages();
  }
  std::vector<std::string> errors;
  for (const ConsoleMessage& m : messages) {
    if (m.level == ConsoleMessage::Level::kError) {
      errors.push_back(m.text);
    } else if (m.level == ConsoleMessage::Level::kWarn) {
      warnings->push_back(fmt::format("{}: urdfdom: {}", doc.source(), m.text));
    }
  }
  if (!exception_text.empty()) errors.push_back(exception_text);
  // urdfdom reports some failures (an unreadable <inertial>) only on the console and still
  // returns a model, with the link's mass silently 0; every error is fatal here.
  if (model != nullptr && errors.empty()) return model;
  if (model != nullptr) Unlink(model.get());
  if (errors.empty()) errors.push_back("the model could not be parsed (no reason given)");
  UrdfDocument::Fail(ElementOfUrdfdomMessages(messages, doc), "urdfdom: " + Join(errors, "; "));
}

}  // namespace orthodyn::internal
