#pragma once

// The first pass over a URDF: the XML as TinyXML reads it, before urdfdom builds its model, for
// what urdfdom cannot say or forgets: where XML is broken, whether the joints form a cycle (which
// urdfdom would leak), the order of the elements, and the line of each <link> and <joint>, so that
// every message can point at its element ("robot.urdf:42: joint 'elbow': ..."). Then urdfdom's
// parse, with its console output captured into the error or the warnings.

#include <urdf_parser/urdf_parser.h>

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace orthodyn::internal {

/// "a, b, c" from {"a", "b", "c"} and ", ".
std::string Join(const std::vector<std::string>& parts, const char* separator);

/// A URDF's text as TinyXML sees it: the robot's name, the document order of the links and
/// joints, and the line of each, by name.
class UrdfDocument {
 public:
  /// Parses `xml` with TinyXML and refuses cycles of joints.
  /// @throws UrdfError "source:row:col: malformed XML: ..." for broken XML, and
  ///   "source:line: joint 'j3': the joints 'j2', 'j3' form a cycle (...)" for a cycle.
  UrdfDocument(const std::string& xml, std::string source);

  /// The file as given, or the name passed to LoadUrdfString.
  const std::string& source() const { return source_; }
  const std::string& robot_name() const { return robot_name_; }
  /// Names in document order (the first element of each name).
  const std::vector<std::string>& link_order() const { return link_order_; }
  const std::vector<std::string>& joint_order() const { return joint_order_; }

  /// "robot.urdf:42", the line of the first <link> (<joint>) of that name; "robot.urdf" when the
  /// document has none.
  std::string LinkSource(std::string_view name) const;
  std::string JointSource(std::string_view name) const;
  /// "robot.urdf:42: link 'arm'", "robot.urdf:7: joint 'elbow'", "robot.urdf:1: robot 'r'".
  std::string Link(std::string_view name) const;
  std::string Joint(std::string_view name) const;
  std::string Robot() const;

  /// @throws UrdfError "element: problem", element as made by Link(), Joint() or Robot().
  [[noreturn]] static void Fail(const std::string& element, const std::string& problem);

 private:
  std::string SourceAt(const std::map<std::string, int, std::less<>>& lines,
                       std::string_view name) const;

  std::string source_;
  std::string robot_name_;
  int robot_line_ = 0;
  std::vector<std::string> link_order_, joint_order_;
  std::map<std::string, int, std::less<>> link_line_, joint_line_;
};

/// urdfdom's model of the same text. urdfdom's errors (console_bridge output, also when it returns
/// a model) become a UrdfError naming the element the first message names, at its line; its
/// warnings are appended to `warnings` prefixed with the file.
/// @throws UrdfError "robot.urdf:7: joint 'j2': urdfdom: Joint [j2] is of type REVOLUTE but ..."
urdf::ModelInterfaceSharedPtr ParseWithUrdfdom(const std::string& xml, const UrdfDocument& doc,
                                               std::vector<std::string>* warnings);

/// urdfdom links its tree with shared_ptrs (child_links, child_joints, parent_joint): cutting them
/// on exit frees a model that would otherwise leak through a reference cycle.
struct UnlinkOnExit {
  urdf::ModelInterface* model;
  ~UnlinkOnExit();
};

}  // namespace orthodyn::internal
