#pragma once
// One factorization of a sparse symmetric positive definite matrix, reused for many right-hand sides:
// Eigen's SimplicialLDLT, or CHOLMOD's supernodal Cholesky when asked for and built in (MESHMORPH_CHOLMOD).

#include <memory>
#include <mutex>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "meshmorph/interpolate/shape_interpolation.h"

namespace meshmorph::detail {

class SpdSolver {
 public:
  // @throws Error when the matrix cannot be factorized by either solver
  SpdSolver(const Eigen::SparseMatrix<double>& A, PoissonSolver wanted);
  ~SpdSolver();

  // Solves A X = B for the columns of B. Safe to call from several threads.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;
  PoissonSolver kind() const { return kind_; }

 private:
  struct Cholmod;
  struct Ldlt;
  std::unique_ptr<Cholmod> cholmod_;
  std::unique_ptr<Ldlt> ldlt_;
  PoissonSolver kind_ = PoissonSolver::kSimplicialLDLT;
  mutable std::mutex cholmod_mutex_;  // CHOLMOD's solve writes to its shared workspace
};

}  // namespace meshmorph::detail
