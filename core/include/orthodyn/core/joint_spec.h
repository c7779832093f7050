#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

/// Everything a factory needs to build one joint, whatever its type. `name` and `source` appear in
/// every message about the joint.
struct ORTHODYN_EXPORT JointSpec {
  std::string name;                ///< "elbow"
  std::string type;                ///< registry key: "spherical", "acme.gear"
  std::vector<BodyIndex> bodies;   ///< parent first, then child; kWorld allowed
  Mat34 X_PJ = Mat34::Identity();  ///< joint frame J on the parent: [R_PJ | p_PoJo_P]
  Mat34 X_CJ = Mat34::Identity();  ///< joint frame J on the child
  Vec3 axis = Vec3::UnitZ();       ///< in J, unit length
  std::map<std::string, std::string> attributes;  ///< plugin parameters, as written
  std::string source;  ///< "robot.urdf: joint 'elbow'", or empty for code
  /// Recorded for later use by limit elements, not enforced (one entry per joint velocity, or
  /// empty): position limits, effort and velocity limits as URDF gives them.
  std::vector<double> lower, upper, effort_limit, velocity_limit;

  /// "joint 'elbow'", prefixed by `source` when that is set and does not name the joint already
  /// ("robot.urdf:42: joint 'elbow'"): how every message about the joint starts.
  std::string Label() const;

  /// @name Typed attributes
  /// Each parses attributes[key] as a whole (surrounding spaces allowed). The forms without a
  /// fallback require the key. A missing key or a value that does not parse (or, for numbers, is
  /// not finite) throws ModelError "<Label()>: attribute '<key>' = '<text>': <what is wrong>".
  ///@{
  bool HasAttribute(std::string_view key) const;
  std::string StringAttribute(std::string_view key) const;
  std::string StringAttribute(std::string_view key, std::string_view fallback) const;
  double DoubleAttribute(std::string_view key) const;
  double DoubleAttribute(std::string_view key, double fallback) const;
  int IntAttribute(std::string_view key) const;
  int IntAttribute(std::string_view key, int fallback) const;
  /// Three numbers separated by spaces: "0 0 1".
  Vec3 Vec3Attribute(std::string_view key) const;
  Vec3 Vec3Attribute(std::string_view key, const Vec3& fallback) const;
  ///@}
};

}  // namespace orthodyn
