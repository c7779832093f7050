#include "orthodyn/solvers/cholmod_solver.h"

#include <cholmod.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstring>

#include "orthodyn/core/error.h"

namespace orthodyn {

struct CholmodSolver::Impl {
  using Factorization = CholmodSolver::Factorization;
  cholmod_common common;
  cholmod_sparse* A = nullptr;
  cholmod_factor* L = nullptr;
  cholmod_dense* B = nullptr;
  // cholmod_solve2 keeps these between calls, so that repeated solves allocate nothing.
  cholmod_dense* X = nullptr;
  cholmod_dense* Y = nullptr;
  cholmod_dense* E = nullptr;

  explicit Impl(Factorization factorization) {
    cholmod_start(&common);
    common.print = 0;  // the library never prints; statuses become messages
    common.error_handler = nullptr;
    if (factorization == Factorization::kQuasiDefiniteLdlt) {
      common.supernodal = CHOLMOD_SIMPLICIAL;
      common.final_ll = 0;
    }
  }
  ~Impl() {
    cholmod_free_dense(&X, &common);
    cholmod_free_dense(&Y, &common);
    cholmod_free_dense(&E, &common);
    cholmod_free_dense(&B, &common);
    cholmod_free_factor(&L, &common);
    cholmod_free_sparse(&A, &common);
    cholmod_finish(&common);
  }
};

namespace {
std::string StatusText(int status) {
  switch (status) {
    case CHOLMOD_OK:
      return "ok";
    case CHOLMOD_NOT_POSDEF:
      return "matrix not positive definite";
    case CHOLMOD_OUT_OF_MEMORY:
      return "out of memory";
    case CHOLMOD_TOO_LARGE:
      return "problem too large";
    case CHOLMOD_INVALID:
      return "invalid input";
    case CHOLMOD_GPU_PROBLEM:
      return "GPU problem";
    case CHOLMOD_NOT_INSTALLED:
      return "method not installed";
    case CHOLMOD_DSMALL:
      return "diagonal entry tiny";
    default:
      return fmt::format("status {}", status);
  }
}
}  // namespace

CholmodSolver::CholmodSolver(Factorization factorization)
    : impl_(std::make_unique<Impl>(factorization)) {}
CholmodSolver::~CholmodSolver() = default;

void CholmodSolver::Analyze(int n, const std::vector<int>& col_ptr,
                            const std::vector<int>& row_index) {
  ORTHODYN_DEMAND(static_cast<int>(col_ptr.size()) == n + 1);
  cholmod_common* c = &impl_->common;
  cholmod_free_factor(&impl_->L, c);
  cholmod_free_sparse(&impl_->A, c);
  cholmod_free_dense(&impl_->B, c);
  const size_t nnz = row_index.size();
  impl_->A = cholmod_allocate_sparse(static_cast<size_t>(n), static_cast<size_t>(n), nnz,
                                     /*sorted=*/1, /*packed=*/1, /*stype=*/-1, CHOLMOD_REAL, c);
  if (impl_->A == nullptr) {
    throw std::runtime_error(fmt::format("CholmodSolver::Analyze(): {}", StatusText(c->status)));
  }
  std::copy(col_ptr.begin(), col_ptr.end(), static_cast<int*>(impl_->A->p));
  std::copy(row_index.begin(), row_index.end(), static_cast<int*>(impl_->A->i));
  std::fill_n(static_cast<double*>(impl_->A->x), nnz, 0.0);
  impl_->L = cholmod_analyze(impl_->A, c);
  if (impl_->L == nullptr || c->status < CHOLMOD_OK) {
    throw std::runtime_error(fmt::format("CholmodSolver::Analyze(): symbolic analysis failed: {}",
                                         StatusText(c->status)));
  }
  impl_->B = cholmod_zeros(static_cast<size_t>(n), 1, CHOLMOD_REAL, c);
  if (impl_->B == nullptr || c->status < CHOLMOD_OK) {
    throw std::runtime_error(
        fmt::format("CholmodSolver::Analyze(): cannot allocate the right-hand side: {}",
                    StatusText(c->status)));
  }
  ++num_analyses_;
}

double* CholmodSolver::values() { return static_cast<double*>(impl_->A->x); }
const double* CholmodSolver::values() const { return static_cast<const double*>(impl_->A->x); }

FactorStatus CholmodSolver::Factorize() {
  cholmod_common* c = &impl_->common;
  ORTHODYN_DEMAND(impl_->L != nullptr);
  cholmod_factorize(impl_->A, impl_->L, c);
  ++num_factorizations_;
  FactorStatus status;
  // A failed LLᵀ leaves minor < n (the column where a pivot was not positive), whatever the
  // status; a status below CHOLMOD_OK is CHOLMOD's own failure; CHOLMOD_NOT_POSDEF and
  // CHOLMOD_DSMALL are numerical.
  const size_t minor = impl_->L->minor;
  if (c->status != CHOLMOD_OK || minor < impl_->L->n) {
    status.ok = false;
    status.singular = c->status >= CHOLMOD_OK;
    if (minor < impl_->L->n) {
      const int* perm = static_cast<const int*>(impl_->L->Perm);
      status.failed_row = perm != nullptr ? perm[minor] : static_cast<int>(minor);
    }
    status.message = StatusText(c->status == CHOLMOD_OK ? CHOLMOD_NOT_POSDEF : c->status);
  }
  return status;
}

FactorStatus CholmodSolver::Solve(const double* b, double* x) {
  cholmod_common* c = &impl_->common;
  ORTHODYN_DEMAND(impl_->L != nullptr);
  const size_t n = impl_->L->n;
  std::memcpy(impl_->B->x, b, n * sizeof(double));
  const int ok = cholmod_solve2(CHOLMOD_A, impl_->L, impl_->B, nullptr, &impl_->X, nullptr,
                                &impl_->Y, &impl_->E, c);
  FactorStatus status;
  if (!ok || impl_->X == nullptr || c->status < CHOLMOD_OK) {
    status.ok = false;
    status.message = StatusText(c->status);
    return status;
  }
  std::memcpy(x, impl_->X->x, n * sizeof(double));
  return status;
}

double CholmodSolver::rcond() {
  const double value = cholmod_rcond(impl_->L, &impl_->common);
  if (value < 0.0 || impl_->common.status < CHOLMOD_OK) {
    throw std::runtime_error(
        fmt::format("CholmodSolver::rcond(): {}", StatusText(impl_->common.status)));
  }
  return value;
}

void CholmodSolver::PivotsByRow(double* d) const {
  const cholmod_factor* L = impl_->L;
  ORTHODYN_DEMAND(L != nullptr);
  const int* perm = static_cast<const int*>(L->Perm);
  const double* x = static_cast<const double*>(L->x);
  auto row_of = [&](size_t k) { return perm != nullptr ? perm[k] : static_cast<int>(k); };
  if (!L->is_super) {
    // In a simplicial factor the first entry of each column is the diagonal: D's, or L's.
    const int* col = static_cast<const int*>(L->p);
    for (size_t k = 0; k < L->n; ++k) {
      const double diagonal = x[col[k]];
      d[row_of(k)] = L->is_ll ? diagonal * diagonal : diagonal;
    }
    return;
  }
  // A supernode s holds columns super[s] .. super[s+1]−1 as one dense column-major block of
  // pi[s+1] − pi[s] rows starting at px[s]; its leading square is lower triangular.
  const int* super = static_cast<const int*>(L->super);
  const int* pi = static_cast<const int*>(L->pi);
  const int* px = static_cast<const int*>(L->px);
  for (size_t s = 0; s < L->nsuper; ++s) {
    const int rows = pi[s + 1] - pi[s];
    for (int k = super[s]; k < super[s + 1]; ++k) {
      const int local = k - super[s];
      const double diagonal = x[px[s] + local + static_cast<ptrdiff_t>(local) * rows];
      d[row_of(static_cast<size_t>(k))] = diagonal * diagonal;
    }
  }
}

std::vector<int> CholmodSolver::permutation() const {
  ORTHODYN_DEMAND(impl_->L != nullptr);
  const auto n = static_cast<int>(impl_->L->n);
  const int* perm = static_cast<const int*>(impl_->L->Perm);
  std::vector<int> out(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) out[static_cast<size_t>(k)] = perm != nullptr ? perm[k] : k;
  return out;
}

int CholmodSolver::size() const { return impl_->L == nullptr ? 0 : static_cast<int>(impl_->L->n); }

std::string CholmodSolver::method() const {
  if (impl_->L == nullptr) return "none";
  return impl_->L->is_super ? "supernodal" : "simplicial";
}

}  // namespace orthodyn
