#pragma once
// The SUNDIALS objects of one run, made in one place: its SUNContext, its serial vectors, and the dense matrix and
// dense LU solver of BDF. Private header.
#include "sundials/handles.hpp"

namespace vibrodrill::detail {

class Library {
 public:
  /// A new SUNContext.
  Library();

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
};

}  // namespace vibrodrill::detail
