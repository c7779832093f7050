#pragma once

// The scene's XML as tinyxml2 reads it, and every check on it that does not need the model: which
// elements and attributes exist, which are required, how numbers, vectors and poses are written.
// Every error goes through Fail(), so that each message starts `file:line: element 'name':`.

#include <tinyxml2.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "orthodyn/core/types.h"

namespace orthodyn::internal {

using SceneElement = tinyxml2::XMLElement;

/// The children of an element, in document order: `for (const SceneElement& e : Children(root))`.
std::vector<const SceneElement*> Children(const SceneElement& parent, const char* tag = nullptr);

class SceneDocument {
 public:
  /// @throws SceneError "source:line: malformed XML: ..." or, for another root than <scene>,
  ///   "source:line: <robot>: the root element must be <scene>".
  SceneDocument(const std::string& xml, std::string source);

  const std::string& source() const { return source_; }
  const SceneElement& root() const { return *doc_.RootElement(); }

  /// "scene.xml:12: body 'bob'", or "scene.xml:3: <gravity>" for an element without a name.
  std::string Label(const SceneElement& e) const;
  /// "scene.xml:12".
  std::string Line(const SceneElement& e) const;
  /// @throws SceneError "<Label(e)>: problem".
  [[noreturn]] void Fail(const SceneElement& e, std::string_view problem) const;

  /// Refuses an attribute outside `allowed` (naming the allowed ones).
  void CheckAttributes(const SceneElement& e, std::initializer_list<const char*> allowed) const;
  /// Refuses a child element outside `allowed` (naming the allowed ones).
  void CheckChildren(const SceneElement& e, std::initializer_list<const char*> allowed) const;

  /// @name Attributes
  /// The forms without a fallback require the attribute. Numbers must parse as a whole and be
  /// finite.
  ///@{
  std::string String(const SceneElement& e, const char* name) const;
  std::optional<std::string> OptionalString(const SceneElement& e, const char* name) const;
  double Number(const SceneElement& e, const char* name) const;
  double Number(const SceneElement& e, const char* name, double fallback) const;
  /// Any count of numbers separated by spaces (or commas).
  std::vector<double> Numbers(const SceneElement& e, const char* name) const;
  Vec3 Vector(const SceneElement& e, const char* name) const;
  Vec3 Vector(const SceneElement& e, const char* name, const Vec3& fallback) const;
  bool Bool(const SceneElement& e, const char* name, bool fallback) const;
  /// [R(rpy) | xyz] from the attributes xyz and rpy (URDF's convention), identity when absent.
  Mat34 Pose(const SceneElement& e) const;
  /// Names separated by spaces.
  std::vector<std::string> Names(const SceneElement& e, const char* name) const;
  ///@}

 private:
  tinyxml2::XMLDocument doc_;
  std::string source_;
};

}  // namespace orthodyn::internal
