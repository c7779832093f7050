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
  // The matrix CHOLMOD factors: the caller's, already permuted by the fill-reducing ordering and
  // stored as its upper triangle, so that with the natural ordering cholmod_factorize uses it as
  // it is. Given in the caller's order (lower), CHOLMOD would allocate and fill a permuted
  // transpose on every call.
  cholmod_sparse* A = nullptr;
  cholmod_factor* L = nullptr;
  std::vector<double> values;    // the caller's lower triangle, in the caller's order
  std::vector<int> to_permuted;  // value k of the caller's → entry of A->x
  std::vector<int> permutation;  // position k → the caller's row
  std::vector<double> work;      // n, for the solves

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

CholmodSolver::Ordering CholmodSolver::Order(int n, const std::vector<int>& col_ptr,
                                             const std::vector<int>& row_index,
                                             Factorization factorization) {
  ORTHODYN_DEMAND(static_cast<int>(col_ptr.size()) == n + 1);
  Impl scratch(factorization);  // a cholmod_common of its own, freed on return
  cholmod_common* c = &scratch.common;
  const auto un = static_cast<size_t>(n);
  auto fail = [c](const char* what) {
    throw std::runtime_error(
        fmt::format("CholmodSolver::Order(): {}: {}", what, StatusText(c->status)));
  };
  cholmod_sparse* lower = cholmod_allocate_sparse(un, un, row_index.size(), /*sorted=*/1,
                                                  /*packed=*/1, /*stype=*/-1, CHOLMOD_PATTERN, c);
  if (lower == nullptr) fail("cannot allocate the pattern");
  std::copy(col_ptr.begin(), col_ptr.end(), static_cast<int*>(lower->p));
  std::copy(row_index.begin(), row_index.end(), static_cast<int*>(lower->i));
  cholmod_factor* analysis = cholmod_analyze(lower, c);
  cholmod_free_sparse(&lower, c);
  if (analysis == nullptr || c->status < CHOLMOD_OK) fail("symbolic analysis failed");
  Ordering ordering;
  ordering.permutation.assign(static_cast<const int*>(analysis->Perm),
                              static_cast<const int*>(analysis->Perm) + n);
  ordering.supernodal = analysis->is_super != 0;
  cholmod_free_factor(&analysis, c);
  return ordering;
}

void CholmodSolver::Analyze(int n, const std::vector<int>& col_ptr,
                            const std::vector<int>& row_index) {
  Analyze(n, col_ptr, row_index,
          Order(n, col_ptr, row_index,
                impl_->common.supernodal == CHOLMOD_SIMPLICIAL ? Factorization::kQuasiDefiniteLdlt
                                                               : Factorization::kCholesky));
}

void CholmodSolver::Analyze(int n, const std::vector<int>& col_ptr,
                            const std::vector<int>& row_index, const Ordering& ordering) {
  ORTHODYN_DEMAND(static_cast<int>(col_ptr.size()) == n + 1);
  ORTHODYN_DEMAND(static_cast<int>(ordering.permutation.size()) == n);
  cholmod_common* c = &impl_->common;
  cholmod_free_factor(&impl_->L, c);
  cholmod_free_sparse(&impl_->A, c);
  const size_t nnz = row_index.size();
  const auto un = static_cast<size_t>(n);
  auto fail = [c](const char* what) {
    throw std::runtime_error(
        fmt::format("CholmodSolver::Analyze(): {}: {}", what, StatusText(c->status)));
  };
  impl_->permutation = ordering.permutation;
  std::vector<int> inverse(un);
  for (int k = 0; k < n; ++k) {
    inverse[static_cast<size_t>(impl_->permutation[static_cast<size_t>(k)])] = k;
  }

  // 2. The permuted upper triangle: entry (r, c) of the caller's lower triangle goes to
  //    (min, max) of (inverse[r], inverse[c]), column max, rows sorted.
  std::vector<std::vector<std::pair<int, int>>> columns(un);  // (row, caller's value index)
  for (int col = 0; col < n; ++col) {
    for (int k = col_ptr[static_cast<size_t>(col)]; k < col_ptr[static_cast<size_t>(col) + 1];
         ++k) {
      const int pr = inverse[static_cast<size_t>(row_index[static_cast<size_t>(k)])];
      const int pc = inverse[static_cast<size_t>(col)];
      columns[static_cast<size_t>(std::max(pr, pc))].emplace_back(std::min(pr, pc), k);
    }
  }
  impl_->A = cholmod_allocate_sparse(un, un, nnz, /*sorted=*/1, /*packed=*/1, /*stype=*/1,
                                     CHOLMOD_REAL, c);
  if (impl_->A == nullptr) fail("cannot allocate the matrix");
  int* Ap = static_cast<int*>(impl_->A->p);
  int* Ai = static_cast<int*>(impl_->A->i);
  impl_->to_permuted.assign(nnz, 0);
  int next = 0;
  for (int col = 0; col < n; ++col) {
    Ap[col] = next;
    std::vector<std::pair<int, int>>& entries = columns[static_cast<size_t>(col)];
    std::sort(entries.begin(), entries.end());
    for (const auto& [row, k] : entries) {
      Ai[next] = row;
      impl_->to_permuted[static_cast<size_t>(k)] = next++;
    }
  }
  Ap[n] = next;
  std::fill_n(static_cast<double*>(impl_->A->x), nnz, 0.0);
  impl_->values.assign(nnz, 0.0);
  impl_->work.assign(un, 0.0);

  // 3. The symbolic factor of the permuted matrix in its own order.
  const int nmethods = c->nmethods, ordering0 = c->method[0].ordering, postorder = c->postorder;
  c->nmethods = 1;
  c->method[0].ordering = CHOLMOD_NATURAL;
  c->postorder = 0;
  impl_->L = cholmod_analyze(impl_->A, c);
  c->nmethods = nmethods;
  c->method[0].ordering = ordering0;
  c->postorder = postorder;
  if (impl_->L == nullptr || c->status < CHOLMOD_OK) fail("symbolic analysis failed");
  ++num_analyses_;
}

double* CholmodSolver::values() { return impl_->values.data(); }
const double* CholmodSolver::values() const { return impl_->values.data(); }

FactorStatus CholmodSolver::Factorize() {
  cholmod_common* c = &impl_->common;
  ORTHODYN_DEMAND(impl_->L != nullptr);
  double* Ax = static_cast<double*>(impl_->A->x);
  const std::vector<int>& to = impl_->to_permuted;
  for (size_t k = 0; k < to.size(); ++k) Ax[to[k]] = impl_->values[k];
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
    if (minor < impl_->L->n) status.failed_row = impl_->permutation[minor];
    status.message = StatusText(c->status == CHOLMOD_OK ? CHOLMOD_NOT_POSDEF : c->status);
  }
  return status;
}

// The triangular solves with CHOLMOD's factor, written here: cholmod_solve2 reallocates its
// dense workspaces on every call (their shapes change between calls), and the stepping loop must
// not allocate. L is simplicial (LLᵀ or unit-diagonal LDLᵀ, columns possibly with slack) or
// supernodal (dense column blocks).
FactorStatus CholmodSolver::Solve(const double* b, double* x) {
  const cholmod_factor* L = impl_->L;
  ORTHODYN_DEMAND(L != nullptr);
  FactorStatus status;
  if (L->minor < L->n) {
    status.ok = false;
    status.message = "the factorization failed";
    return status;
  }
  const int n = static_cast<int>(L->n);
  double* y = impl_->work.data();
  const int* perm = impl_->permutation.data();
  for (int k = 0; k < n; ++k) y[k] = b[perm[k]];
  const double* Lx = static_cast<const double*>(L->x);
  if (!L->is_super) {
    const int* Lp = static_cast<const int*>(L->p);
    const int* Li = static_cast<const int*>(L->i);
    const int* Lnz = static_cast<const int*>(L->nz);
    const bool ll = L->is_ll;
    for (int j = 0; j < n; ++j) {  // L y = b (the first entry of a column is its diagonal)
      const int begin = Lp[j], end = Lp[j] + Lnz[j];
      if (ll) y[j] /= Lx[begin];
      const double yj = y[j];
      for (int q = begin + 1; q < end; ++q) y[Li[q]] -= Lx[q] * yj;
    }
    if (!ll) {
      for (int j = 0; j < n; ++j) y[j] /= Lx[Lp[j]];  // D
    }
    for (int j = n - 1; j >= 0; --j) {  // Lᵀ x = y
      const int begin = Lp[j], end = Lp[j] + Lnz[j];
      double yj = y[j];
      for (int q = begin + 1; q < end; ++q) yj -= Lx[q] * y[Li[q]];
      y[j] = ll ? yj / Lx[begin] : yj;
    }
  } else {
    const int* super = static_cast<const int*>(L->super);
    const int* pi = static_cast<const int*>(L->pi);
    const int* px = static_cast<const int*>(L->px);
    const int* Ls = static_cast<const int*>(L->s);
    const auto nsuper = static_cast<int>(L->nsuper);
    for (int s = 0; s < nsuper; ++s) {
      const int k1 = super[s], ncols = super[s + 1] - k1;
      const int* rows = Ls + pi[s];
      const int nrows = pi[s + 1] - pi[s];
      const double* block = Lx + px[s];  // column-major, nrows × ncols
      for (int j = 0; j < ncols; ++j) {
        const double* column = block + static_cast<ptrdiff_t>(j) * nrows;
        const double yj = y[k1 + j] / column[j];
        y[k1 + j] = yj;
        for (int i = j + 1; i < nrows; ++i) y[rows[i]] -= column[i] * yj;
      }
    }
    for (int s = nsuper - 1; s >= 0; --s) {
      const int k1 = super[s], ncols = super[s + 1] - k1;
      const int* rows = Ls + pi[s];
      const int nrows = pi[s + 1] - pi[s];
      const double* block = Lx + px[s];
      for (int j = ncols - 1; j >= 0; --j) {
        const double* column = block + static_cast<ptrdiff_t>(j) * nrows;
        double yj = y[k1 + j];
        for (int i = j + 1; i < nrows; ++i) yj -= column[i] * y[rows[i]];
        y[k1 + j] = yj / column[j];
      }
    }
  }
  for (int k = 0; k < n; ++k) x[perm[k]] = y[k];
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
  const std::vector<int>& perm = impl_->permutation;
  const double* x = static_cast<const double*>(L->x);
  auto row_of = [&](size_t k) { return perm[k]; };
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

int CholmodSolver::size() const { return impl_->L == nullptr ? 0 : static_cast<int>(impl_->L->n); }

std::string CholmodSolver::method() const {
  if (impl_->L == nullptr) return "none";
  return impl_->L->is_super ? "supernodal" : "simplicial";
}

}  // namespace orthodyn
