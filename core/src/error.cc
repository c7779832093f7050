#include "orthodyn/core/error.h"

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>

namespace orthodyn {

ModelError::~ModelError() = default;
PluginError::~PluginError() = default;
StateError::~StateError() = default;

NumericalError::NumericalError(const std::string& message, double t, std::string element,
                               int iterations, double residual)
    : std::runtime_error(message),
      t_(t),
      element_(std::move(element)),
      iterations_(iterations),
      residual_(residual) {}

NumericalError::~NumericalError() = default;

namespace internal {
void DemandFailed(const char* condition, const char* file, int line, const char* function) {
  // An internal invariant failed: the process state can no longer be trusted, so abort rather than
  // throw, and say where.
  std::fprintf(stderr, "orthodyn: internal error: %s:%d: %s(): ORTHODYN_DEMAND(%s) failed\n", file,
               line, function, condition);
  std::abort();
}
}  // namespace internal

}  // namespace orthodyn
