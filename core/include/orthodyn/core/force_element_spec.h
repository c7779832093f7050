#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

/// Everything a plugin's factory needs to build one force element (JointRegistry::
/// RegisterForceElement). `name` and `source` appear in every message about the element.
struct ORTHODYN_EXPORT ForceElementSpec {
  std::string name;  ///< "drag"
  std::string type;  ///< registry key, with a vendor prefix: "acme.linear_drag"
  /// The bodies it acts on, as written (a scene names bodies or URDF links).
  std::vector<BodyIndex> bodies;
  /// One per entry of `bodies`: the named frame on its body, [R_BF | p_BoFo_B]; the identity for a
  /// body, the link's pose on its body for a URDF link merged into another (points and directions
  /// a plugin reads from attributes are in the named frame).
  std::vector<Mat34> body_frames;
  std::vector<JointIndex> joints;                 ///< the joints it acts on, as written
  std::map<std::string, std::string> attributes;  ///< plugin parameters, as written
  std::string source;                             ///< "scene.xml:12", or empty for code

  /// "force element 'drag'", prefixed by `source` when set: how every message about it starts.
  std::string Label() const;

  /// @name Typed attributes, as JointSpec's
  /// A missing key or a value that does not parse (or, for numbers, is not finite) throws
  /// ModelError "<Label()>: attribute '<key>' = '<text>': <what is wrong>".
  ///@{
  bool HasAttribute(std::string_view key) const;
  std::string StringAttribute(std::string_view key) const;
  std::string StringAttribute(std::string_view key, std::string_view fallback) const;
  double DoubleAttribute(std::string_view key) const;
  double DoubleAttribute(std::string_view key, double fallback) const;
  int IntAttribute(std::string_view key) const;
  int IntAttribute(std::string_view key, int fallback) const;
  Vec3 Vec3Attribute(std::string_view key) const;
  Vec3 Vec3Attribute(std::string_view key, const Vec3& fallback) const;
  ///@}
};

}  // namespace orthodyn
