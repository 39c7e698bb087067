#include "spd_solver.h"

#include <Eigen/SparseCholesky>
#ifdef MESHMORPH_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

#include "meshmorph/error.h"

namespace meshmorph::detail {

struct SpdSolver::Ldlt {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
};

#ifdef MESHMORPH_HAVE_CHOLMOD
struct SpdSolver::Cholmod {
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> solver;
};
#else
struct SpdSolver::Cholmod {};
#endif

SpdSolver::SpdSolver(const Eigen::SparseMatrix<double>& A, PoissonSolver wanted) {
#ifdef MESHMORPH_HAVE_CHOLMOD
  if (wanted == PoissonSolver::kCholmod) {
    cholmod_ = std::make_unique<Cholmod>();
    cholmod_->solver.compute(A);
    // A nearly singular matrix (slivers) can stop the Cholesky at a tiny pivot; LDL^T still copes.
    if (cholmod_->solver.info() == Eigen::Success) {
      kind_ = PoissonSolver::kCholmod;
      return;
    }
    cholmod_.reset();
  }
#else
  (void)wanted;
#endif
  ldlt_ = std::make_unique<Ldlt>();
  ldlt_->solver.compute(A);
  MESHMORPH_REQUIRE(ldlt_->solver.info() == Eigen::Success, Error,
                    "shape interpolation: the Poisson system of the source mesh could not be factorized");
  kind_ = PoissonSolver::kSimplicialLDLT;
}

SpdSolver::~SpdSolver() = default;

Eigen::MatrixXd SpdSolver::solve(const Eigen::MatrixXd& B) const {
#ifdef MESHMORPH_HAVE_CHOLMOD
  if (cholmod_) {
    const std::lock_guard<std::mutex> lock(cholmod_mutex_);
    return cholmod_->solver.solve(B);
  }
#endif
  return ldlt_->solver.solve(B);
}

}  // namespace meshmorph::detail
