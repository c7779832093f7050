#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products, used with every Vec3
#include <cstdint>
#include <functional>
#include <limits>

namespace orthodyn {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
/// X = [R | a]: a body's configuration. Column-major, so its 12 numbers in memory are vec(X) =
/// (r1, r2, r3, a), the order of the stacked coordinates x.
using Mat34 = Eigen::Matrix<double, 3, 4>;

/// Unknowns per body: vec([R | a]).
inline constexpr int kBodyCoords = 12;
/// Orthonormality rows per body: r_kᵀ r_l − δ_kl for k ≤ l.
inline constexpr int kOrthonormalityRows = 6;
/// Tangent-space velocity per body: (ω, v) with Ẋ = [R j(ω) | R v], both in body axes.
inline constexpr int kTangentDim = 6;

/// A typed index, so that mixing up a body and a joint index does not compile.
template <typename Tag>
class TypedIndex {
 public:
  constexpr TypedIndex() = default;
  constexpr explicit TypedIndex(int value) : value_(value) {}
  constexpr int value() const { return value_; }
  constexpr bool is_valid() const { return value_ >= 0; }
  friend constexpr bool operator==(TypedIndex a, TypedIndex b) { return a.value_ == b.value_; }
  friend constexpr bool operator!=(TypedIndex a, TypedIndex b) { return a.value_ != b.value_; }
  friend constexpr bool operator<(TypedIndex a, TypedIndex b) { return a.value_ < b.value_; }

 private:
  int value_ = -1;
};

struct BodyTag {};
struct JointTag {};
using BodyIndex = TypedIndex<BodyTag>;
using JointIndex = TypedIndex<JointTag>;

/// The world: the constant body X₀ = [I | 0]. It is never an unknown.
inline constexpr BodyIndex kWorld{-1};

}  // namespace orthodyn
