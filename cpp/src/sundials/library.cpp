#include "sundials/library.hpp"

#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "vibrodrill/errors.hpp"

#if VIBRODRILL_FAST_KERNELS
#include "sundials/fast_kernels.hpp"
#endif

namespace vibrodrill::detail {

Library::Library(bool fast_kernels) : fast_(VIBRODRILL_FAST_KERNELS && fast_kernels) {
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0)
    throw SolverError("SUNContext_Create failed", 0, "", "SUNContext_Create", "");
  ctx_.reset(ctx);
}

VectorPtr Library::vector(sunindextype n) const {
  VectorPtr v(N_VNew_Serial(n, ctx_.get()));
  if (!v) throw SolverError("N_VNew_Serial failed", 0, "", "N_VNew_Serial", "");
#if VIBRODRILL_FAST_KERNELS
  if (fast_) use_fast_vector_ops(v.get());
#endif
  return v;
}

MatrixPtr Library::dense_matrix(sunindextype n) const {
  MatrixPtr A(SUNDenseMatrix(n, n, ctx_.get()));
  if (!A) throw SolverError("dense matrix or solver creation failed", 0, "", "SUNDenseMatrix", "");
#if VIBRODRILL_FAST_KERNELS
  if (fast_) use_fast_matrix_ops(A.get());
#endif
  return A;
}

LinearSolverPtr Library::dense_solver(N_Vector y, SUNMatrix A) const {
  LinearSolverPtr S(SUNLinSol_Dense(y, A, ctx_.get()));
  if (!S) throw SolverError("dense matrix or solver creation failed", 0, "", "SUNLinSol_Dense", "");
#if VIBRODRILL_FAST_KERNELS
  if (fast_) use_fast_dense_solver(S.get());
#endif
  return S;
}

}  // namespace vibrodrill::detail
