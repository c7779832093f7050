#include <fmt/format.h>

#include <stdexcept>

#include "orthodyn/solvers/dopri5.h"
#include "orthodyn/solvers/generalized_alpha.h"
#include "orthodyn/solvers/integrator.h"
#include "orthodyn/solvers/rattle.h"

namespace orthodyn {

std::vector<std::string> IntegratorNames() { return {"rattle", "generalized-alpha", "dopri5"}; }

std::unique_ptr<Integrator> MakeIntegrator(std::string_view name, const Model& model,
                                           IntegratorOptions options) {
  std::unique_ptr<Integrator> integrator;
  if (name == "rattle") integrator = std::make_unique<Rattle>(model);
  if (name == "generalized-alpha") integrator = std::make_unique<GeneralizedAlpha>(model);
  if (name == "dopri5") integrator = std::make_unique<Dopri5>(model);
  if (integrator == nullptr) {
    std::string known;
    for (const std::string& n : IntegratorNames()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument(fmt::format("unknown integrator '{}' (known: {})", name, known));
  }
  integrator->set_options(options);
  return integrator;
}

}  // namespace orthodyn
