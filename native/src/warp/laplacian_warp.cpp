#include "meshmorph/warp/laplacian_warp.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <cmath>
#include <numeric>

#include "meshmorph/error.h"

namespace meshmorph {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;

// Edge weights w_ij of V.12, row i by row. Uniform: 1 per edge (V.9). Tangent (mean value, [Flo03]):
// w_ij = (tan(a/2) + tan(b/2)) / |p_i - p_j| with a, b the corners at p_i of the two faces on edge ij
// (one face on the boundary); these are not symmetric, w_ij != w_ji.
SparseMatrix edge_weights(const VerticesRef& P, const FacesRef& F, bool tangent) {
  std::vector<Triplet> triplets;
  triplets.reserve(static_cast<std::size_t>(F.rows()) * 6);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = F(f, k), j = F(f, (k + 1) % 3), l = F(f, (k + 2) % 3);
      if (!tangent) {
        triplets.emplace_back(i, j, 1.0);
        triplets.emplace_back(i, l, 1.0);
        continue;
      }
      const Eigen::Vector3d a = P.row(j) - P.row(i), b = P.row(l) - P.row(i);
      const double la = a.norm(), lb = b.norm(), sine = a.cross(b).norm();
      MESHMORPH_REQUIRE(la > 0 && lb > 0 && sine > 1e-14 * la * lb, InvalidMeshError, "face ", f,
                        " is degenerate at vertex ", i, ", so its mean value (tangent) weights are undefined");
      const double tan_half = (la * lb - a.dot(b)) / sine;  // tan(theta/2) = (1 - cos) / sin
      triplets.emplace_back(i, j, tan_half / la);
      triplets.emplace_back(i, l, tan_half / lb);
    }
  }
  SparseMatrix W(P.rows(), P.rows());
  W.setFromTriplets(triplets.begin(), triplets.end());
  // Uniform: an inner edge was counted from both of its faces; every edge weighs 1.
  if (!tangent)
    for (int c = 0; c < W.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(W, c); it; ++it) it.valueRef() = 1.0;
  return W;
}

// Row-normalized Laplacian L = I - diag(sum w)^-1 W (V.5, V.12); rows sum to zero, so L of a
// translation is zero.
SparseMatrix normalized_laplacian(const SparseMatrix& W) {
  const Eigen::VectorXd row_sums = W * Eigen::VectorXd::Ones(W.cols());
  std::vector<Triplet> triplets;
  triplets.reserve(static_cast<std::size_t>(W.nonZeros() + W.rows()));
  for (int c = 0; c < W.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(W, c); it; ++it)
      triplets.emplace_back(it.row(), it.col(), -it.value() / row_sums(it.row()));
  for (Eigen::Index i = 0; i < W.rows(); ++i) triplets.emplace_back(i, i, 1.0);
  SparseMatrix L(W.rows(), W.cols());
  L.setFromTriplets(triplets.begin(), triplets.end());
  return L;
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Every connected part needs a handle: the Laplacian only knows positions up to a translation per part.
void require_handle_per_part(const FacesRef& F, Eigen::Index n, const std::vector<char>& is_handle) {
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 1; k < 3; ++k) parent[find_root(parent, F(f, 0))] = find_root(parent, F(f, k));
  std::vector<char> anchored(static_cast<std::size_t>(n), 0);
  for (Eigen::Index i = 0; i < n; ++i)
    if (is_handle[i]) anchored[find_root(parent, static_cast<int>(i))] = 1;
  for (Eigen::Index i = 0; i < n; ++i)
    MESHMORPH_REQUIRE(anchored[find_root(parent, static_cast<int>(i))], Error, "vertex ", i,
                      " lies in a connected part of the mesh without a handle; give every part at least one, "
                      "or its position is undetermined");
}

}  // namespace

const char* to_string(LaplacianVariant variant) {
  switch (variant) {
    case LaplacianVariant::kClassical: return "classical";
    case LaplacianVariant::kUflc: return "uflc";
    case LaplacianVariant::kTlc: return "tlc";
  }
  return "?";
}

MatrixX3d laplacian_warp(const VerticesRef& P, const FacesRef& F, const std::vector<int>& handles,
                         const VerticesRef& handle_positions, LaplacianVariant variant, double weight) {
  const Eigen::Index n = P.rows();
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      MESHMORPH_REQUIRE(F(f, k) >= 0 && F(f, k) < n, InvalidMeshError, "face ", f, " refers to vertex ", F(f, k),
                        ", but the mesh has ", n, " vertices");
  MESHMORPH_REQUIRE(static_cast<Eigen::Index>(handles.size()) == handle_positions.rows(), Error, "there are ",
                    handles.size(), " handles but ", handle_positions.rows(), " handle positions");
  MESHMORPH_REQUIRE(!handles.empty(), Error, "a Laplacian deformation needs at least one handle");
  MESHMORPH_REQUIRE(variant != LaplacianVariant::kClassical || weight > 0, Error,
                    "the weight of the soft constraints must be positive, not ", weight);
  std::vector<char> is_handle(static_cast<std::size_t>(n), 0);
  for (const int h : handles) {
    MESHMORPH_REQUIRE(h >= 0 && h < n, Error, "handle ", h, " does not exist (the mesh has ", n, " vertices)");
    MESHMORPH_REQUIRE(!is_handle[h], Error, "vertex ", h, " is given twice as a handle");
    is_handle[h] = 1;
  }

  const SparseMatrix W = edge_weights(P, F, variant == LaplacianVariant::kTlc);
  const Eigen::VectorXd valence = W * Eigen::VectorXd::Ones(n);
  for (Eigen::Index i = 0; i < n; ++i)
    MESHMORPH_REQUIRE(valence(i) > 0, InvalidMeshError, "vertex ", i,
                      " is in no face, so it has no Laplacian coordinates");
  require_handle_per_part(F, n, is_handle);
  const SparseMatrix L = normalized_laplacian(W);
  const Eigen::MatrixXd delta = L * P;  // the Laplacian coordinates of the input, kept (V.14)

  if (variant == LaplacianVariant::kClassical) {
    // V.15-V.16: min |L x - delta|^2 + omega^2 sum_c |x_c - c|^2, through its normal equations. L is
    // the normalized one of V.5 (the system V.15 is written with it), so omega = 1 weighs a handle like
    // one vertex's Laplacian row.
    SparseMatrix A = SparseMatrix(L.transpose()) * L;
    Eigen::MatrixXd rhs = L.transpose() * delta;
    const double w2 = weight * weight;
    for (std::size_t k = 0; k < handles.size(); ++k) {
      A.coeffRef(handles[k], handles[k]) += w2;
      rhs.row(handles[k]) += w2 * handle_positions.row(static_cast<Eigen::Index>(k));
    }
    Eigen::SimplicialLDLT<SparseMatrix> solver(A);
    MESHMORPH_REQUIRE(solver.info() == Eigen::Success, Error, "the least-squares Laplacian system could not be factored");
    const Eigen::MatrixXd X = solver.solve(rhs);
    MESHMORPH_REQUIRE(solver.info() == Eigen::Success && X.allFinite(), Error,
                      "the least-squares Laplacian system could not be solved");
    return X;
  }

  // UFLC and TLC: the thesis replaces "the normal equations corresponding to control vertices with
  // constraint equations" (§V.2.5). We read this as the square system L x = delta with each handle's
  // row replaced by x_h = c_h (as in [Sor06]'s hard constraints); substituting the known x_h leaves
  // L_ff x_f = delta_f - L_fh c over the free vertices f. Handles then land exactly.
  std::vector<Eigen::Index> free_index(static_cast<std::size_t>(n), -1);
  Eigen::Index free_count = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (!is_handle[i]) free_index[i] = free_count++;
  MatrixX3d X(n, 3);
  for (std::size_t k = 0; k < handles.size(); ++k) X.row(handles[k]) = handle_positions.row(static_cast<Eigen::Index>(k));
  if (free_count == 0) return X;

  // With uniform weights, row i of L times its valence d_i is the symmetric graph Laplacian D - A
  // (V.7), whose free block is positive definite once every part has a handle: LDL^T. Mean value
  // weights are not symmetric, so TLC needs an LU factorization.
  const bool uniform = variant == LaplacianVariant::kUflc;
  std::vector<Triplet> triplets;
  Eigen::MatrixXd rhs(free_count, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    if (!is_handle[i]) rhs.row(free_index[i]) = delta.row(i) * (uniform ? valence(i) : 1.0);
  for (int c = 0; c < L.outerSize(); ++c) {
    for (SparseMatrix::InnerIterator it(L, c); it; ++it) {
      const Eigen::Index i = it.row(), j = it.col();
      if (is_handle[i]) continue;
      const double value = it.value() * (uniform ? valence(i) : 1.0);
      if (is_handle[j])
        rhs.row(free_index[i]) -= value * X.row(j);
      else
        triplets.emplace_back(free_index[i], free_index[j], value);
    }
  }
  SparseMatrix A(free_count, free_count);
  A.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::MatrixXd Xf;
  if (uniform) {
    Eigen::SimplicialLDLT<SparseMatrix> solver(A);
    MESHMORPH_REQUIRE(solver.info() == Eigen::Success, Error, "the UFLC system could not be factored");
    Xf = solver.solve(rhs);
  } else {
    A.makeCompressed();
    Eigen::SparseLU<SparseMatrix> solver;
    solver.analyzePattern(A);
    solver.factorize(A);
    MESHMORPH_REQUIRE(solver.info() == Eigen::Success, Error, "the TLC system could not be factored: ",
                      solver.lastErrorMessage());
    Xf = solver.solve(rhs);
  }
  MESHMORPH_REQUIRE(Xf.allFinite(), Error, "the Laplacian system gave non-finite positions");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!is_handle[i]) X.row(i) = Xf.row(free_index[i]);
  return X;
}

}  // namespace meshmorph
