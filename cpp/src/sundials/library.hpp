#pragma once
// The SUNDIALS objects of one run, made in one place: its SUNContext, its serial vectors, and the dense matrix and
// dense LU solver of BDF. Private header.
//
// This is the one switch of the optimised kernels (sundials/fast_kernels.hpp): every vector, matrix and solver
// made here runs them when the build has them (CMake option VIBRODRILL_FAST_KERNELS) and the run asks for them
// (Options::optimised_kernels); the copies the integrators clone from these objects inherit their ops.
#include "sundials/handles.hpp"

namespace vibrodrill::detail {

class Library {
 public:
  /// A new SUNContext; fast_kernels: whether the run asks for the optimised kernels.
  explicit Library(bool fast_kernels);

  /// Whether the objects made here run the optimised kernels (asked for, and built in).
  bool fast_kernels() const { return fast_; }
  /// The run's SUNContext, for the integrators and nonlinear solvers made with it.
  SUNContext context() const { return ctx_.get(); }

  /// A serial vector of n elements.
  VectorPtr vector(sunindextype n) const;
  /// A dense n x n matrix.
  MatrixPtr dense_matrix(sunindextype n) const;
  /// A dense LU solver (partial pivoting) for A, with y as its template vector.
  LinearSolverPtr dense_solver(N_Vector y, SUNMatrix A) const;

 private:
  ContextPtr ctx_;
  bool fast_ = false;
};

}  // namespace vibrodrill::detail
