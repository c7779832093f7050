#pragma once

#include <stdexcept>
#include <string>

#include "orthodyn/export.h"

namespace orthodyn {

/// Bad user input while building a model: a non-physical body, an unknown body, a malformed joint.
/// The message names the element and what is wrong.
class ORTHODYN_EXPORT ModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
  ~ModelError() override;
};

/// A joint plugin that cannot be loaded: the file cannot be opened, has no entry point
/// `orthodyn_register_joints`, was built against another plugin interface version, or its
/// registration failed. The message names the file and the problem.
class ORTHODYN_EXPORT PluginError : public ModelError {
 public:
  using ModelError::ModelError;
  ~PluginError() override;
};

/// A state that cannot be simulated: a reflection instead of a rotation, wrong sizes, NaN.
class ORTHODYN_EXPORT StateError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
  ~StateError() override;
};

/// A numerical failure during a step: Newton did not converge, a factorization failed. Carries the
/// time and the scene element at fault, so that a caller can report or retry.
class ORTHODYN_EXPORT NumericalError : public std::runtime_error {
 public:
  NumericalError(const std::string& message, double t, std::string element, int iterations = 0,
                 double residual = 0.0);
  ~NumericalError() override;
  double time() const { return t_; }
  const std::string& element() const { return element_; }
  int iterations() const { return iterations_; }
  double residual() const { return residual_; }

 private:
  double t_;
  std::string element_;
  int iterations_;
  double residual_;
};

namespace internal {
[[noreturn]] ORTHODYN_EXPORT void DemandFailed(const char* condition, const char* file, int line,
                                               const char* function);
}  // namespace internal

}  // namespace orthodyn

/// An internal invariant, armed in every build type: a violation is a bug in orthodyn, not bad
/// input.
#define ORTHODYN_DEMAND(condition)                                                  \
  do {                                                                              \
    if (!(condition)) {                                                             \
      ::orthodyn::internal::DemandFailed(#condition, __FILE__, __LINE__, __func__); \
    }                                                                               \
  } while (false)
