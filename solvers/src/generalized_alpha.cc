#include "orthodyn/solvers/generalized_alpha.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "constraint_hessian.h"
#include "gmres.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/invariants.h"
#include "orthodyn/core/model.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/joint_inputs.h"
#include "solver_scratch.h"
#include "step_residuals.h"

namespace orthodyn {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
// Near its floors the residual wanders instead of falling (a row's evaluation error is a sum of
// up to 32 rounded terms in the built-in joints, times 2 for the rounding of x): a residual
// within this many floors that has stopped falling is round-off, as in RattleOptions.
constexpr double kStagnationFloors = 64.0;
// β' S₀ H is small against the identity wherever the step resolves the bodies' motion (it is
// about h² times the reactions' curvature over the mass), and GMRES then needs a few vectors; a
// step where it is not gets the best correction this many vectors give, and Newton goes on.
constexpr int kMaxKrylovVectors = 20;
// The most a step may exceed the one its history was formed at and still start from it. Error
// control takes half steps and grows the next pair by at most 4 (integrator.cc): a ratio of at
// most 8, which never starts afresh.
constexpr double kMaxHistoryStretch = 16.0;

using internal::MaxAbs;
using internal::OrthonormalityVelocityResidual;

// s_orth = G_orth(x) u per body: the entries k ≤ l of Rᵀ U_R + U_Rᵀ R (the derivative of
// RᵀR − I along u), in the order of CalcOrthonormalityResiduals.
void MultiplyOrthonormalityJacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                    Eigen::VectorXd* out) {
  const Eigen::Index nb = x.size() / kBodyCoords;
  for (Eigen::Index b = 0; b < nb; ++b) {
    const Mat3 R = Eigen::Map<const Mat34>(x.data() + kBodyCoords * b).leftCols<3>();
    const Mat3 U = Eigen::Map<const Mat34>(u.data() + kBodyCoords * b).leftCols<3>();
    const Mat3 C = R.transpose() * U + U.transpose() * R;
    out->segment<kOrthonormalityRows>(kOrthonormalityRows * b) << C(0, 0), C(0, 1), C(0, 2),
        C(1, 1), C(1, 2), C(2, 2);
  }
}

WorkspaceOptions WithCompliantRows(const Model& model, WorkspaceOptions options) {
  options.compliant_rows = model.num_compliant_groups() > 0;
  return options;
}

const GeneralizedAlphaOptions& Checked(const GeneralizedAlphaOptions& options) {
  if (!(options.rho_infinity >= 0.0 && options.rho_infinity <= 1.0)) {
    throw std::invalid_argument(fmt::format(
        "GeneralizedAlpha: rho_infinity must be in [0, 1], got {}", options.rho_infinity));
  }
  if (!(options.newton_tolerance > 0.0)) {
    throw std::invalid_argument(fmt::format(
        "GeneralizedAlpha: newton_tolerance must be positive, got {}", options.newton_tolerance));
  }
  if (options.max_newton_iterations < 1) {
    throw std::invalid_argument(
        fmt::format("GeneralizedAlpha: max_newton_iterations must be at least 1, got {}",
                    options.max_newton_iterations));
  }
  return options;
}

}  // namespace

bool GeneralizedAlpha::HistoryPoint::Matches(const State& state) const {
  return valid && state.t == t && state.x == x && state.xdot == xdot;
}

GeneralizedAlpha::GeneralizedAlpha(const Model& model, GeneralizedAlphaOptions options,
                                   WorkspaceOptions workspace_options)
    : Integrator(model, IntegratorOptions{}),
      options_(Checked(options)),
      ws_(model, WithCompliantRows(model, workspace_options)),
      trial_(model) {
  const double rho = options_.rho_infinity;
  alpha_m_ = (2.0 * rho - 1.0) / (rho + 1.0);
  alpha_f_ = rho / (rho + 1.0);
  gamma_ = 0.5 + alpha_f_ - alpha_m_;
  beta_ = 0.25 * (gamma_ + 0.5) * (gamma_ + 0.5);
  stats_.symbolic_analyses = ws_.num_symbolic_analyses();

  const KktStructure& structure = ws_.scratch().kkt.structure();
  solved_compliant_ = structure.compliant_rows;
  num_joint_rows_ = structure.num_joint_rows;
  num_compliant_rows_ = structure.num_rows - structure.num_joint_rows;
  for (Eigen::VectorXd* v : {&compliant_k_, &compliant_d_, &compliant_D_}) {
    v->setZero(num_compliant_rows_);
  }
  for (int i = 0; i < (solved_compliant_ ? model.num_compliant_groups() : 0); ++i) {
    const CompliantRows& rows = model.compliant_group(i);
    const int off = model.row_group_offset(model.num_joints() + i) - num_joint_rows_;
    compliant_k_.segment(off, rows.num_rows()).setConstant(rows.stiffness());
    compliant_d_.segment(off, rows.num_rows()).setConstant(rows.damping());
  }
  const Eigen::Index n = model.num_coordinates();
  for (HistoryPoint* p : {&end_, &start_, &step_}) {
    for (Eigen::VectorXd* v : {&p->x, &p->xdot, &p->a, &p->xddot}) v->setZero(n);
  }
  for (Eigen::VectorXd* v : {&end_prev_xddot_, &x_pred_, &xdot_pred_, &xddot_, &xddot_next_}) {
    v->setZero(n);
  }
  g_dot_.setZero(structure.num_rows);
  g_xddot_.setZero(structure.num_rows);
  if (options_.newton_hessian != NewtonHessian::kNever) {
    hessian_ = std::make_unique<internal::ConstraintHessian>(model, structure.num_groups);
    gmres_ = std::make_unique<internal::Gmres>(n, kMaxKrylovVectors);
    Lambda_.assign(static_cast<size_t>(model.num_bodies()), Mat3::Zero());
    for (Eigen::VectorXd* v :
         {&step_change_, &hessian_product_, &response_, &correction_, &newton_rhs_}) {
      v->setZero(n);
    }
    mu_scratch_.setZero(structure.num_rows);
    zero_orth_.setZero(kOrthonormalityRows * model.num_bodies());
    zero_joint_.setZero(structure.num_rows);
  }
}

GeneralizedAlpha::~GeneralizedAlpha() = default;

void GeneralizedAlpha::Restart() {
  Integrator::Restart();
  stats_.symbolic_analyses = ws_.num_symbolic_analyses();
  factorizations_before_run_ = ws_.num_numeric_factorizations();
  end_.valid = false;
  start_.valid = false;
  end_prev_h_ = 0.0;
}

void GeneralizedAlpha::BeginRun(const State& state) {
  StartEnergyTracking(state, options_.track_energy);
}

std::int64_t GeneralizedAlpha::NumFactorizations() const {
  return ws_.num_numeric_factorizations() - factorizations_before_run_;
}

void GeneralizedAlpha::StartStep(const State& state, double h, const Eigen::VectorXd* extra_force) {
  const Model& model = this->model();
  internal::SolverScratch& ws = ws_.scratch();
  const bool from_end = end_.Matches(state);
  const HistoryPoint* from = from_end ? &end_ : start_.Matches(state) ? &start_ : nullptr;
  // A step far shorter than this one (a sliver landing on an output time) solved Φ / β' with β'
  // tiny: its ẍ carries the positions' round-off divided by its h², and rescaling its a_n by
  // h / a_h multiplies that again. Such a history is worth less than a fresh start.
  if (from != nullptr && from->a_h > 0.0 && h > kMaxHistoryStretch * from->a_h) from = nullptr;
  step_.x = state.x;
  step_.xdot = state.xdot;
  step_.t = state.t;
  step_.valid = true;
  if (from != nullptr) {
    step_.xddot = from->xddot;
    // a_n ≈ ẍ(t_n + (α_m − α_f) h_n): the offset from ẍ_n scales with the step.
    const double scale = from->a_h > 0.0 ? h / from->a_h : 0.0;
    step_.a = from->xddot + scale * (from->a - from->xddot);
    step_.a_h = h;
    xddot_ = step_.xddot;
    if (from_end && end_prev_h_ > 0.0) {  // ẍ is smooth in t: extrapolate it to t_{n+1}
      xddot_.noalias() += (h / end_prev_h_) * (step_.xddot - end_prev_xddot_);
    }
    return;
  }
  // A fresh start: ẍ_0 from the step's own KKT matrix at x_0, i.e. forward dynamics with the
  // compliant forces as the step linearizes them, λ = −k g − d ġ − (k β' + d γ') (G ẍ + Ġ ẋ).
  // For an element the step resolves this is the exact ẍ_0 to O(h d / m + h² k / m), which the
  // start tolerates (a_0 = ẍ_0 is itself O(h) from the ẍ(t_0 + (α_m − α_f) h) the method
  // carries). For one it does not, the exact ẍ_0 is an impulse the step cannot follow: started
  // from it, the step overshoots (the chain of 1 g bodies stretched at rest, h d / m = 1e4,
  // k = 1e9, ρ∞ = 0.9, gains energy ×600), while from this ẍ_0 no linear mode started at rest
  // gains energy, for any h² k / m, h d / m and ρ∞ (checked on a grid of the three).
  ws.inputs.Bind(state.x, &state.xdot, state.t, &state.reference_positions);
  ws.kkt.Factorize(state.x, ws.inputs, state.t);
  ws.x_factored = state.x;
  CalcGeneralizedForces(model, state, ws.f,
                        solved_compliant_ ? ForceSelection::kExplicitOnly : ForceSelection::kAll);
  if (extra_force != nullptr) ws.f += *extra_force;
  internal::CalcGamma(model, state, &ws);
  const Eigen::Index n_j = num_joint_rows_;
  if (num_compliant_rows_ > 0) {
    CalcJointResiduals(model, ws.inputs, ws.phi_joint);
    ws.kkt.MultiplyJointJacobian(state.xdot, g_dot_);
    for (Eigen::Index i = 0; i < num_compliant_rows_; ++i) {
      ws.s_joint(n_j + i) -= compliant_D_(i) * (compliant_k_(i) * ws.phi_joint(n_j + i) +
                                                compliant_d_(i) * g_dot_(n_j + i));
    }
  }
  ws.kkt.Solve(ws.f, ws.s_orth, ws.s_joint, &step_.xddot, &ws_.mu);
  step_.a = step_.xddot;
  step_.a_h = 0.0;
  xddot_ = step_.xddot;
}

double GeneralizedAlpha::ResidualInFloors(int* worst, double* rows_in_floors) const {
  const internal::SolverScratch& ws = ws_.scratch();
  const Eigen::Index n_orth = ws.phi_orth.size();
  double in_floors = -1.0;
  auto consider = [&](double value, Eigen::Index index) {
    // NaN compares false: a non-finite residual is reported as the worst
    if (!(value <= in_floors)) {
      in_floors = value;
      *worst = static_cast<int>(index);
    }
  };
  for (Eigen::Index i = 0; i < n_orth; ++i) consider(std::abs(ws.phi_orth(i)) / orth_floor_, i);
  for (Eigen::Index i = 0; i < num_joint_rows_; ++i) {
    consider(std::abs(ws.phi_joint(i)) / ws.phi_floor(i), n_orth + i);
  }
  *rows_in_floors = in_floors;
  consider(change_ / change_floor_, n_orth + num_joint_rows_ + change_coordinate_);
  return in_floors;
}

// Rows 0 .. 6 nb − 1 are orthonormality rows, then the joint rows, then (the change of x) the
// coordinates.
std::string GeneralizedAlpha::ElementOf(int worst) const {
  const Model& model = this->model();
  const internal::SolverScratch& ws = ws_.scratch();
  const int n_orth = static_cast<int>(ws.phi_orth.size());
  if (worst < n_orth) {
    return fmt::format("body '{}' (orthonormality of R)",
                       model.body(BodyIndex(worst / kOrthonormalityRows)).name());
  }
  if (worst < n_orth + num_joint_rows_) {
    return model.RowGroupLabel(ws.kkt.structure().row_joint[static_cast<size_t>(worst - n_orth)]);
  }
  const int coordinate = worst - n_orth - num_joint_rows_;
  return model.BodyLabel(BodyIndex(coordinate / kBodyCoords));
}

void GeneralizedAlpha::FillNewtonFailure(int iterations, double in_floors, int worst,
                                         double residual, double t, StepFailure* failure) const {
  const internal::SolverScratch& ws = ws_.scratch();
  const int n_orth = static_cast<int>(ws.phi_orth.size());
  failure->kind = StepFailure::Kind::kNewton;
  failure->t = t;
  failure->iterations = iterations;
  failure->residual = residual;
  failure->element = ElementOf(worst);
  const bool is_change = worst >= n_orth + num_joint_rows_;
  const double floor = worst < n_orth ? orth_floor_
                       : is_change    ? change_floor_
                                      : ws.phi_floor(worst - n_orth);
  failure->what = fmt::format(
      "Newton on the index-3 equations did not converge in {} iterations (max |Φ| = {:.3g}; "
      "worst {} at {}: {:.3g} times its round-off floor {:.3g}, tolerance {:g} floors)",
      iterations, residual, is_change ? "change of x" : "row", failure->element, in_floors, floor,
      options_.newton_tolerance);
}

void GeneralizedAlpha::AddHessianTerm(double beta_h, double floor) {
  internal::SolverScratch& ws = ws_.scratch();
  ws.kkt.RecoverLambda(xddot_next_, ws.f, ws_.mu, &Lambda_);
  hessian_->Assemble(ws.inputs, ws_.mu, Lambda_);
  // u = S(f + β' H (u − ẍ^k), s) with S the factor's solve; as u = u₀ + w with u₀ = S(f, s),
  // (I − β' S₀ H) w = β' S₀ H (u₀ − ẍ^k), S₀ the solve with s = 0.
  step_change_ = xddot_next_ - xddot_;
  auto times_s0_h = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::VectorXd* out) {
    hessian_->Multiply(v, &hessian_product_);
    hessian_product_ *= beta_h;
    ws.kkt.Solve(hessian_product_, zero_orth_, zero_joint_, out, &mu_scratch_);
  };
  times_s0_h(step_change_, &response_);
  // w moves x by β' w: what GMRES leaves in it, at most β' ‖residual‖, stays below the round-off
  // of x.
  const double tolerance = 0.1 * floor / beta_h;
  if (!(response_.norm() > tolerance)) return;
  auto apply = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::VectorXd* out) {
    times_s0_h(v, &newton_rhs_);
    *out = v - newton_rhs_;
  };
  gmres_->Solve(apply, response_, tolerance, &correction_);
  // The same u once more through the full right-hand side, for the multipliers that go with it.
  step_change_ += correction_;
  hessian_->Multiply(step_change_, &hessian_product_);
  newton_rhs_ = ws.f;
  newton_rhs_.noalias() += beta_h * hessian_product_;
  ws.kkt.Solve(newton_rhs_, ws.s_orth, ws.s_joint, &xddot_next_, &ws_.mu);
}

bool GeneralizedAlpha::TryStep(State* state, double h, const Eigen::VectorXd* extra_force,
                               StepFailure* failure) {
  const Model& model = this->model();
  internal::SolverScratch& ws = ws_.scratch();
  const Eigen::Index n_j = num_joint_rows_;
  const Eigen::Index n_c = num_compliant_rows_;
  const double t = state->t;
  const double t1 = t + h;
  const double ratio = (1.0 - alpha_f_) / (1.0 - alpha_m_);
  const double beta_h = h * h * beta_ * ratio;  // β' = dx_{n+1}/dẍ_{n+1}
  const double gamma_h = h * gamma_ * ratio;    // γ' = dẋ_{n+1}/dẍ_{n+1}
  if (n_c > 0 && h != compliance_h_) {
    for (Eigen::Index i = 0; i < n_c; ++i) {
      compliant_D_(i) = 1.0 / (compliant_k_(i) * beta_h + compliant_d_(i) * gamma_h);
    }
    ws.kkt.SetCompliance(compliant_D_);
    compliance_h_ = h;
  }
  // A start that cannot be factored is the caller's state: no smaller step helps, so it throws.
  StartStep(*state, h, extra_force);
  if (!xddot_.allFinite()) {
    Eigen::Index first = 0;
    while (first < xddot_.size() && std::isfinite(xddot_(first))) ++first;
    failure->kind = StepFailure::Kind::kNotFinite;
    failure->t = t;
    failure->element = model.BodyLabel(BodyIndex(static_cast<int>(first / kBodyCoords)));
    failure->what =
        fmt::format("the accelerations at the start of the step are not finite (first at {})",
                    failure->element);
    return false;
  }

  // x^k = x_pred + β' ẍ^k and ẋ^k = ẋ_pred + γ' ẍ^k, with a_{n+1} = a_part + ratio ẍ_{n+1}.
  const double a_factor = 1.0 / (1.0 - alpha_m_);
  x_pred_ = step_.x;
  x_pred_.noalias() += h * step_.xdot;
  x_pred_.noalias() += (h * h * (0.5 - beta_) - h * h * beta_ * alpha_m_ * a_factor) * step_.a;
  x_pred_.noalias() += (h * h * beta_ * alpha_f_ * a_factor) * step_.xddot;
  xdot_pred_ = step_.xdot;
  xdot_pred_.noalias() += (h * (1.0 - gamma_) - h * gamma_ * alpha_m_ * a_factor) * step_.a;
  xdot_pred_.noalias() += (h * gamma_ * alpha_f_ * a_factor) * step_.xddot;
  trial_.t = t1;
  trial_.reference_positions = state->reference_positions;
  const ForceSelection forces =
      solved_compliant_ ? ForceSelection::kExplicitOnly : ForceSelection::kAll;

  int iterations = 0;
  double residual = 0.0;  // max |Φ| over the orthonormality and joint rows
  double in_floors = 0.0, one_ago = 0.0, two_ago = 0.0;
  // The iteration contracts linearly (generalized_alpha.h); with evaluation noise e per
  // iteration the error settles at e / (1 − ρ). ρ is measured far above the floors.
  double contraction = 0.0;
  int worst = 0;
  bool use_hessian = options_.newton_hessian == NewtonHessian::kAlways;
  double last_change = 0.0, change_before = 0.0;
  for (;;) {
    trial_.x = x_pred_;
    trial_.x.noalias() += beta_h * xddot_;
    trial_.xdot = xdot_pred_;
    trial_.xdot.noalias() += gamma_h * xddot_;
    ws.inputs.Bind(trial_.x, &trial_.xdot, t1, &trial_.reference_positions);
    CalcOrthonormalityResiduals(trial_.x, ws.phi_orth);
    CalcJointResiduals(model, ws.inputs, ws.phi_joint);
    if (iterations >= 1) {
      // Floors (GeneralizedAlphaOptions), with G at the last iterate: it changes x^k's floor
      // only in its last digits.
      const double spread = beta_h * MaxAbs(xddot_);
      const double coordinate_scale = std::max(1.0, MaxAbs(trial_.x)) + spread;
      ws.kkt.MultiplyAbsJointJacobian(trial_.x, ws.phi_floor);
      ws.phi_floor = kEpsilon * (ws.phi_floor.array() + coordinate_scale).matrix();
      orth_floor_ = kEpsilon * (2.0 + spread);
      change_floor_ = kEpsilon * coordinate_scale;
      residual = std::max(MaxAbs(ws.phi_orth), MaxAbs(ws.phi_joint.head(n_j)));
      if (options_.newton_observer) options_.newton_observer(iterations, residual, change_);
      two_ago = one_ago;
      one_ago = in_floors;
      double rows_in_floors = 0.0;
      in_floors = ResidualInFloors(&worst, &rows_in_floors);
      if (in_floors <= options_.newton_tolerance) break;
      if (iterations >= 2 && one_ago > 1e3 * kStagnationFloors) {
        contraction = std::max(contraction, std::min(in_floors / one_ago, 0.99));
      }
      const double noise = kStagnationFloors / (1.0 - contraction);
      const bool slow = (iterations >= 2 && in_floors > 0.5 * one_ago) ||
                        (iterations >= 3 && in_floors > 0.25 * two_ago);
      if (slow && in_floors <= noise) break;  // round-off, not failure
      // Next to a singular configuration (a four-bar's collinear passage) the rows hold to
      // round-off while the change of x stalls above its floor: it is round-off amplified by the
      // nearly singular matrix, and where a row is quadratic in a direction Newton fixes that
      // direction only to √ε. A stalled change below that is the accuracy the configuration
      // allows; the error control judges what it does to the step.
      if (slow && rows_in_floors <= options_.newton_tolerance &&
          change_ <= std::sqrt(kEpsilon) * coordinate_scale) {
        break;
      }
      // At a contraction ρ the tolerance is ln(tolerance / residual) / ln ρ iterations away; a
      // step that cannot get there within the limit is rejected now rather than after it.
      const bool hopeless =
          iterations >= 3 && contraction > 0.0 &&
          iterations + std::log(options_.newton_tolerance / in_floors) / std::log(contraction) >
              options_.max_newton_iterations;
      const bool diverging = iterations >= 2 && in_floors >= one_ago;
      if (hessian_ != nullptr && iterations >= 2 &&
          last_change > kSlowNewtonContraction * change_before) {
        use_hessian = true;
      }
      if (iterations >= options_.max_newton_iterations || hopeless || diverging ||
          !std::isfinite(in_floors)) {
        FillNewtonFailure(iterations, in_floors, worst, residual, t, failure);
        if (diverging && std::isfinite(in_floors)) {
          failure->what +=
              fmt::format("; the iteration stopped contracting ({:.3g} floors after {:.3g})",
                          in_floors, one_ago);
        }
        stats_.newton_iterations += iterations;
        return false;
      }
    }
    try {
      ws.kkt.Factorize(trial_.x, ws.inputs, t1);
    } catch (const NumericalError& e) {
      ws.x_factored.setConstant(std::numeric_limits<double>::quiet_NaN());
      failure->kind = StepFailure::Kind::kFactorization;
      failure->t = t;
      failure->iterations = iterations;
      failure->residual = residual;
      failure->element = e.element();
      failure->what =
          fmt::format("the factorization at Newton iterate {} failed: {}", iterations, e.what());
      stats_.newton_iterations += iterations;
      return false;
    }
    ws.x_factored = trial_.x;
    CalcGeneralizedForces(model, trial_, ws.f, forces);
    if (extra_force != nullptr) ws.f += *extra_force;
    // Constraint rows: G u = G ẍ^k − Φ(x^k) / β', Newton on Φ(x_{n+1}) = 0 in ẍ_{n+1}.
    MultiplyOrthonormalityJacobian(trial_.x, xddot_, &ws.s_orth);
    ws.s_orth.noalias() -= (1.0 / beta_h) * ws.phi_orth;
    ws.kkt.MultiplyJointJacobian(xddot_, g_xddot_);
    ws.s_joint.head(n_j) = g_xddot_.head(n_j) - (1.0 / beta_h) * ws.phi_joint.head(n_j);
    if (n_c > 0) {
      // Compliant rows: λ = −k g − d ġ at t_{n+1}, linearized in ẍ_{n+1}.
      ws.kkt.MultiplyJointJacobian(trial_.xdot, g_dot_);
      for (Eigen::Index i = 0; i < n_c; ++i) {
        ws.s_joint(n_j + i) =
            g_xddot_(n_j + i) - compliant_D_(i) * (compliant_k_(i) * ws.phi_joint(n_j + i) +
                                                   compliant_d_(i) * g_dot_(n_j + i));
      }
    }
    ws.kkt.Solve(ws.f, ws.s_orth, ws.s_joint, &xddot_next_, &ws_.mu);
    if (use_hessian && xddot_next_.allFinite()) {
      const double coordinate_scale =
          std::max(1.0, MaxAbs(trial_.x)) + beta_h * MaxAbs(xddot_next_);
      AddHessianTerm(beta_h, kEpsilon * coordinate_scale);
    }
    ++iterations;
    if (!xddot_next_.allFinite()) {
      Eigen::Index first = 0;
      while (first < xddot_next_.size() && std::isfinite(xddot_next_(first))) ++first;
      failure->kind = StepFailure::Kind::kNotFinite;
      failure->t = t;
      failure->iterations = iterations;
      failure->residual = residual;
      failure->element = model.BodyLabel(BodyIndex(static_cast<int>(first / kBodyCoords)));
      failure->what =
          fmt::format("the accelerations of Newton iterate {} are not finite (first at {})",
                      iterations, failure->element);
      stats_.newton_iterations += iterations;
      return false;
    }
    change_ = beta_h * (xddot_next_ - xddot_).cwiseAbs().maxCoeff(&change_coordinate_);
    change_before = last_change;
    last_change = change_;
    xddot_.swap(xddot_next_);
  }
  stats_.newton_iterations += iterations;

  // x_{n+1} = x^k; the factor is at x^{k−1}, which differs from it within the floors, so it
  // serves the projection as the factor at x_{n+1} would.
  if (options_.project_velocities) {
    // M w − Gᵀλ = M ẋ_{n+1}, G w = 0 on the constraint rows (scleronomic), and the compliant
    // rows, which are forces, keep their rate: G w + D λ = G ẋ_{n+1}.
    MultiplyMassMatrix(model, trial_.xdot, ws.rhs);
    ws.s_orth.setZero();
    ws.s_joint.setZero();
    if (n_c > 0) {
      ws.kkt.MultiplyJointJacobian(trial_.xdot, g_dot_);
      ws.s_joint.tail(n_c) = g_dot_.tail(n_c);
    }
    ws.kkt.Solve(ws.rhs, ws.s_orth, ws.s_joint, &ws.u, &ws_.mu);
    if (!ws.u.allFinite()) {
      Eigen::Index first = 0;
      while (first < ws.u.size() && std::isfinite(ws.u(first))) ++first;
      failure->kind = StepFailure::Kind::kNotFinite;
      failure->t = t;
      failure->iterations = iterations;
      failure->element = model.BodyLabel(BodyIndex(static_cast<int>(first / kBodyCoords)));
      failure->what = fmt::format(
          "the projected velocities at the end of the step are not finite (first at {})",
          failure->element);
      return false;
    }
    trial_.xdot.swap(ws.u);
  } else if (!trial_.xdot.allFinite()) {
    failure->kind = StepFailure::Kind::kNotFinite;
    failure->t = t;
    failure->iterations = iterations;
    failure->element = "the velocities";
    failure->what = "the velocities at the end of the step are not finite";
    return false;
  }

  // The step is taken: its start becomes the history's start, its end the history's end.
  start_.x.swap(step_.x);
  start_.xdot.swap(step_.xdot);
  start_.a.swap(step_.a);
  start_.xddot.swap(step_.xddot);
  start_.t = step_.t;
  start_.a_h = step_.a_h;
  start_.valid = true;
  end_prev_xddot_ = start_.xddot;
  end_prev_h_ = h;
  end_.x = trial_.x;
  end_.xdot = trial_.xdot;
  end_.xddot = xddot_;
  end_.a = start_.xddot;
  end_.a *= alpha_f_ * a_factor;
  end_.a.noalias() -= (alpha_m_ * a_factor) * start_.a;
  end_.a.noalias() += ratio * xddot_;
  end_.t = t1;
  end_.a_h = h;
  end_.valid = true;

  state->x = trial_.x;
  state->xdot = trial_.xdot;
  state->t = t1;
  // No angle moves by π in one step that Newton converged on, so the new reference is unambiguous.
  if (model.num_joint_positions() > 0) UpdateReferencePositions(model, state);
  // The reference positions are part of where the step ends; a next step from here reads them.
  stats_.numeric_factorizations = NumFactorizations();
  ws.kkt.MultiplyJointJacobian(state->xdot, g_dot_);
  const double velocity_residual =
      std::max(MaxAbs(g_dot_.head(n_j)), OrthonormalityVelocityResidual(*state));
  RecordStep(*state, residual, velocity_residual, options_.track_energy);
  return true;
}

}  // namespace orthodyn
