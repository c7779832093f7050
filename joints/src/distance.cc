#include "orthodyn/joints/distance.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace orthodyn {

DistanceJoint::DistanceJoint(JointSpec spec)
    : FramedJoint(std::move(spec), "distance", AxisUse::kIgnored) {
  const auto it = this->spec().attributes.find("length");
  if (it != this->spec().attributes.end()) {
    // strtod, not std::stod: no exception type to translate, and the whole text must be a number.
    const char* text = it->second.c_str();
    char* end = nullptr;
    errno = 0;
    length_ = std::strtod(text, &end);
    while (end != nullptr && (*end == ' ' || *end == '\t')) ++end;
    if (end == text || *end != '\0' || errno == ERANGE) {
      ThrowSpecError(fmt::format("attribute length = '{}' is not a number", it->second));
    }
    if (!std::isfinite(length_) || length_ <= 0.0) {
      ThrowSpecError(fmt::format("length must be positive and finite, got {}", it->second));
    }
  } else {
    length_ = (p_PJ() - p_CJ()).norm();
    if (!(length_ > 0.0)) {
      ThrowSpecError(fmt::format(
          "length must be positive, got {} (no 'length' attribute, and the J origins p_PJ and p_CJ "
          "coincide at the reference pose, which gives L = 0)",
          length_));
    }
  }
  AddRow(primitives::Distance(p_PJ(), p_CJ(), length_));
}

}  // namespace orthodyn
