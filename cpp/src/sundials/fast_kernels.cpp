// The kernels of fast_kernels.hpp: SUNDIALS 6.4's serial vector, dense matrix and dense LU algorithms, operation
// for operation (so the results are bitwise the library's), compiled with the project's optimisation flags and
// without floating-point contraction (-ffp-contract=off, cpp/CMakeLists.txt).
#include "sundials/fast_kernels.hpp"

#include <sundials/sundials_math.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>

namespace vibrodrill::detail {
namespace {

// ---- serial vector kernels (nvector_serial.c) ----

inline sunindextype len(N_Vector v) { return NV_LENGTH_S(v); }
inline sunrealtype* dat(N_Vector v) { return NV_DATA_S(v); }
inline sunrealtype rsqrt(sunrealtype x) { return x <= 0.0 ? 0.0 : std::sqrt(x); }  // SUNRsqrt

void axpy(sunrealtype a, N_Vector x, N_Vector y) {  // Vaxpy_Serial: y <- a x + y
  const sunindextype n = len(x);
  const sunrealtype* xd = dat(x);
  sunrealtype* yd = dat(y);
  if (a == 1.0) {
    for (sunindextype i = 0; i < n; ++i) yd[i] += xd[i];
  } else if (a == -1.0) {
    for (sunindextype i = 0; i < n; ++i) yd[i] -= xd[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) yd[i] += a * xd[i];
  }
}

void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  if (b == 1.0 && z == y) return axpy(a, x, y);
  if (a == 1.0 && z == x) return axpy(b, y, x);
  const sunindextype n = len(x);
  sunrealtype* zd = dat(z);
  if (a == 1.0 && b == 1.0) {  // VSum
    const sunrealtype *xd = dat(x), *yd = dat(y);
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
    return;
  }
  bool test = false;
  if ((test = (a == 1.0 && b == -1.0)) || (a == -1.0 && b == 1.0)) {  // VDiff(v2, v1): v2 - v1
    const sunrealtype* v1 = dat(test ? y : x);
    const sunrealtype* v2 = dat(test ? x : y);
    for (sunindextype i = 0; i < n; ++i) zd[i] = v2[i] - v1[i];
    return;
  }
  if ((test = (a == 1.0)) || b == 1.0) {  // VLin1(c, v1, v2): c v1 + v2
    const sunrealtype c = test ? b : a;
    const sunrealtype* v1 = dat(test ? y : x);
    const sunrealtype* v2 = dat(test ? x : y);
    for (sunindextype i = 0; i < n; ++i) zd[i] = (c * v1[i]) + v2[i];
    return;
  }
  if ((test = (a == -1.0)) || b == -1.0) {  // VLin2(c, v1, v2): c v1 - v2
    const sunrealtype c = test ? b : a;
    const sunrealtype* v1 = dat(test ? y : x);
    const sunrealtype* v2 = dat(test ? x : y);
    for (sunindextype i = 0; i < n; ++i) zd[i] = (c * v1[i]) - v2[i];
    return;
  }
  const sunrealtype *xd = dat(x), *yd = dat(y);
  if (a == b) {  // VScaleSum
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
    return;
  }
  if (a == -b) {  // VScaleDiff
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
    return;
  }
  for (sunindextype i = 0; i < n; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
}

void constant(sunrealtype c, N_Vector z) {
  const sunindextype n = len(z);
  sunrealtype* zd = dat(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c;
}

void prod(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = len(x);
  const sunrealtype *xd = dat(x), *yd = dat(y);
  sunrealtype* zd = dat(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

void div(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = len(x);
  const sunrealtype *xd = dat(x), *yd = dat(y);
  sunrealtype* zd = dat(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}

void scale(sunrealtype c, N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  sunrealtype* zd = dat(z);
  if (z == x) {  // VScaleBy
    for (sunindextype i = 0; i < n; ++i) zd[i] *= c;
    return;
  }
  const sunrealtype* xd = dat(x);
  if (c == 1.0) {  // VCopy
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i];
  } else if (c == -1.0) {  // VNeg
    for (sunindextype i = 0; i < n; ++i) zd[i] = -xd[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
  }
}

void absolute(N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  const sunrealtype* xd = dat(x);
  sunrealtype* zd = dat(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]);
}

void inv(N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  const sunrealtype* xd = dat(x);
  sunrealtype* zd = dat(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_const(N_Vector x, sunrealtype b, N_Vector z) {
  const sunindextype n = len(x);
  const sunrealtype* xd = dat(x);
  sunrealtype* zd = dat(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

sunrealtype dot(N_Vector x, N_Vector y) {
  const sunindextype n = len(x);
  const sunrealtype *xd = dat(x), *yd = dat(y);
  sunrealtype sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) sum += xd[i] * yd[i];
  return sum;
}

sunrealtype max_norm(N_Vector x) {
  const sunindextype n = len(x);
  const sunrealtype* xd = dat(x);
  sunrealtype m = 0.0;
  for (sunindextype i = 0; i < n; ++i)
    if (std::fabs(xd[i]) > m) m = std::fabs(xd[i]);
  return m;
}

sunrealtype wsqr_sum(N_Vector x, N_Vector w) {
  const sunindextype n = len(x);
  const sunrealtype *xd = dat(x), *wd = dat(w);
  sunrealtype sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const sunrealtype p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

sunrealtype wsqr_sum_mask(N_Vector x, N_Vector w, N_Vector id) {
  const sunindextype n = len(x);
  const sunrealtype *xd = dat(x), *wd = dat(w), *idd = dat(id);
  sunrealtype sum = 0.0;
  for (sunindextype i = 0; i < n; ++i)
    if (idd[i] > 0.0) {
      const sunrealtype p = xd[i] * wd[i];
      sum += p * p;
    }
  return sum;
}

sunrealtype wrms_norm(N_Vector x, N_Vector w) {
  return rsqrt(wsqr_sum(x, w) / static_cast<sunrealtype>(len(x)));
}

sunrealtype wrms_norm_mask(N_Vector x, N_Vector w, N_Vector id) {
  return rsqrt(wsqr_sum_mask(x, w, id) / static_cast<sunrealtype>(len(x)));
}

sunrealtype min_value(N_Vector x) {
  const sunindextype n = len(x);
  const sunrealtype* xd = dat(x);
  sunrealtype m = xd[0];
  for (sunindextype i = 1; i < n; ++i)
    if (xd[i] < m) m = xd[i];
  return m;
}

sunrealtype wl2_norm(N_Vector x, N_Vector w) { return rsqrt(wsqr_sum(x, w)); }

sunrealtype l1_norm(N_Vector x) {
  const sunindextype n = len(x);
  const sunrealtype* xd = dat(x);
  sunrealtype sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) sum += std::fabs(xd[i]);
  return sum;
}

void compare(sunrealtype c, N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  const sunrealtype* xd = dat(x);
  sunrealtype* zd = dat(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]) >= c ? 1.0 : 0.0;
}

booleantype inv_test(N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  const sunrealtype* xd = dat(x);
  sunrealtype* zd = dat(z);
  booleantype ok = SUNTRUE;
  for (sunindextype i = 0; i < n; ++i) {
    if (xd[i] == 0.0)
      ok = SUNFALSE;
    else
      zd[i] = 1.0 / xd[i];
  }
  return ok;
}

booleantype constr_mask(N_Vector c, N_Vector x, N_Vector m) {
  const sunindextype n = len(x);
  const sunrealtype *cd = dat(c), *xd = dat(x);
  sunrealtype* md = dat(m);
  bool violated = false;
  for (sunindextype i = 0; i < n; ++i) {
    md[i] = 0.0;
    if (cd[i] == 0.0) continue;
    if ((std::fabs(cd[i]) > 1.5 && xd[i] * cd[i] <= 0.0) || (std::fabs(cd[i]) > 0.5 && xd[i] * cd[i] < 0.0))
      md[i] = 1.0, violated = true;
  }
  return violated ? SUNFALSE : SUNTRUE;
}

sunrealtype min_quotient(N_Vector num, N_Vector denom) {
  const sunindextype n = len(num);
  const sunrealtype *nd = dat(num), *dd = dat(denom);
  bool first = true;
  sunrealtype m = BIG_REAL;
  for (sunindextype i = 0; i < n; ++i) {
    if (dd[i] == 0.0) continue;
    m = first ? nd[i] / dd[i] : SUNMIN(m, nd[i] / dd[i]);
    first = false;
  }
  return m;
}

sunrealtype* array_pointer(N_Vector v) { return dat(v); }

// Fused and vector-array operations: the generic fallbacks of sundials_nvector.c (what the library runs when a
// serial vector leaves these ops unset, as N_VNew_Serial does), without the per-call dispatch. The fallbacks are
// sequences of element-wise operations, so running them element by element (j outer) gives the same values,
// even when an output aliases an input: element j only ever depends on element j. A coefficient of +-1 in
// N_VLinearSum's special cases gives the same value as the general formula (1 x = x, z + (-x) = z - x).
int linear_combination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z) {
  // N_VScale(c0, X0, z), then N_VLinearSum(c_i, X_i, 1, z, z): z <- z + c_i X_i
  const sunindextype n = len(z);
  sunrealtype* zd = dat(z);
  for (sunindextype j = 0; j < n; ++j) {
    zd[j] = c[0] * dat(X[0])[j];
    for (int i = 1; i < nvec; ++i) zd[j] += c[i] * dat(X[i])[j];
  }
  return 0;
}

int scale_add_multi(int nvec, sunrealtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  // N_VLinearSum(a_i, x, 1, Y_i, Z_i): Z_i <- a_i x + Y_i
  const sunindextype n = len(x);
  sunrealtype* xd = dat(x);
  for (sunindextype j = 0; j < n; ++j)
    for (int i = 0; i < nvec; ++i) dat(Z[i])[j] = a[i] * xd[j] + dat(Y[i])[j];
  return 0;
}

int dot_prod_multi(int nvec, N_Vector x, N_Vector* Y, sunrealtype* d) {
  for (int i = 0; i < nvec; ++i) d[i] = dot(x, Y[i]);
  return 0;
}

int linear_sum_array(int nvec, sunrealtype a, N_Vector* X, sunrealtype b, N_Vector* Y, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) linear_sum(a, X[i], b, Y[i], Z[i]);
  return 0;
}

int scale_array(int nvec, sunrealtype* c, N_Vector* X, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) scale(c[i], X[i], Z[i]);
  return 0;
}

int const_array(int nvec, sunrealtype c, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) constant(c, Z[i]);
  return 0;
}

int wrms_norm_array(int nvec, N_Vector* X, N_Vector* W, sunrealtype* nrm) {
  for (int i = 0; i < nvec; ++i) nrm[i] = wrms_norm(X[i], W[i]);
  return 0;
}

int wrms_norm_mask_array(int nvec, N_Vector* X, N_Vector* W, N_Vector id, sunrealtype* nrm) {
  for (int i = 0; i < nvec; ++i) nrm[i] = wrms_norm_mask(X[i], W[i], id);
  return 0;
}

// ---- dense matrix kernels (sunmatrix_dense.c), column-major ----

int mat_zero(SUNMatrix A) {
  sunrealtype* a = SM_DATA_D(A);
  const sunindextype n = SM_LDATA_D(A);
  for (sunindextype i = 0; i < n; ++i) a[i] = 0.0;
  return SUNMAT_SUCCESS;
}

int mat_copy(SUNMatrix A, SUNMatrix B) {  // B = A
  if (SM_ROWS_D(A) != SM_ROWS_D(B) || SM_COLUMNS_D(A) != SM_COLUMNS_D(B)) return SUNMAT_ILL_INPUT;
  for (sunindextype j = 0; j < SM_COLUMNS_D(A); ++j)
    for (sunindextype i = 0; i < SM_ROWS_D(A); ++i) SM_ELEMENT_D(B, i, j) = SM_ELEMENT_D(A, i, j);
  return SUNMAT_SUCCESS;
}

int mat_scale_add_identity(sunrealtype c, SUNMatrix A) {  // A = c A + I
  for (sunindextype j = 0; j < SM_COLUMNS_D(A); ++j) {
    sunrealtype* col = SM_COLUMN_D(A, j);
    for (sunindextype i = 0; i < SM_ROWS_D(A); ++i) {
      col[i] *= c;
      if (i == j) col[i] += 1.0;
    }
  }
  return SUNMAT_SUCCESS;
}

int mat_vec(SUNMatrix A, N_Vector x, N_Vector y) {  // y = A x
  const sunrealtype* xd = dat(x);
  sunrealtype* yd = dat(y);
  if (x == y || len(x) != SM_COLUMNS_D(A) || len(y) != SM_ROWS_D(A)) return SUNMAT_ILL_INPUT;
  for (sunindextype i = 0; i < SM_ROWS_D(A); ++i) yd[i] = 0.0;
  for (sunindextype j = 0; j < SM_COLUMNS_D(A); ++j) {
    const sunrealtype* col = SM_COLUMN_D(A, j);
    for (sunindextype i = 0; i < SM_ROWS_D(A); ++i) yd[i] += col[i] * xd[j];
  }
  return SUNMAT_SUCCESS;
}

SUNMatrix mat_clone(SUNMatrix A) {
  SUNMatrix B = SUNDenseMatrix(SM_ROWS_D(A), SM_COLUMNS_D(A), A->sunctx);
  if (B) use_fast_matrix_ops(B);
  return B;
}

// ---- dense LU (SUNDlsMat_denseGETRF / denseGETRS), column-major, partial pivoting ----

sunindextype lu_factor(sunrealtype** a, sunindextype m, sunindextype n, sunindextype* p) {
  const sunindextype kmax = m < n ? m : n;
  for (sunindextype k = 0; k < kmax; ++k) {
    sunrealtype* col_k = a[k];
    sunindextype l = k;  // pivot row: the first of the largest |a_ik|
    for (sunindextype i = k + 1; i < m; ++i)
      if (std::fabs(col_k[i]) > std::fabs(col_k[l])) l = i;
    p[k] = l;
    if (col_k[l] == 0.0) return k + 1;
    if (l != k)
      for (sunindextype i = 0; i < n; ++i) {
        const sunrealtype t = a[i][l];
        a[i][l] = a[i][k];
        a[i][k] = t;
      }
    const sunrealtype mult = 1.0 / col_k[k];
    for (sunindextype i = k + 1; i < m; ++i) col_k[i] *= mult;
    for (sunindextype j = k + 1; j < n; ++j) {
      sunrealtype* col_j = a[j];
      const sunrealtype a_kj = col_j[k];
      if (a_kj != 0.0)
        for (sunindextype i = k + 1; i < m; ++i) col_j[i] -= a_kj * col_k[i];
    }
  }
  return 0;
}

void lu_solve(sunrealtype** a, sunindextype n, const sunindextype* p, sunrealtype* b) {
  for (sunindextype k = 0; k < n; ++k) {
    const sunindextype pk = p[k];
    if (pk != k) {
      const sunrealtype t = b[k];
      b[k] = b[pk];
      b[pk] = t;
    }
  }
  for (sunindextype k = 0; k < n - 1; ++k) {
    const sunrealtype* col_k = a[k];
    for (sunindextype i = k + 1; i < n; ++i) b[i] -= col_k[i] * b[k];
  }
  for (sunindextype k = n - 1; k > 0; --k) {
    const sunrealtype* col_k = a[k];
    b[k] /= col_k[k];
    for (sunindextype i = 0; i < k; ++i) b[i] -= col_k[i] * b[k];
  }
  b[0] /= a[0][0];
}

SUNLinearSolverContent_Dense dense_content(SUNLinearSolver S) {
  return static_cast<SUNLinearSolverContent_Dense>(S->content);
}

int dense_setup(SUNLinearSolver S, SUNMatrix A) {
  if (!A || SUNMatGetID(A) != SUNMATRIX_DENSE || SM_ROWS_D(A) != SM_COLUMNS_D(A)) {
    dense_content(S)->last_flag = SUNLS_ILL_INPUT;
    return SUNLS_ILL_INPUT;
  }
  auto* c = dense_content(S);
  c->last_flag = lu_factor(SM_COLS_D(A), SM_ROWS_D(A), SM_COLUMNS_D(A), c->pivots);
  return c->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

int dense_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype) {
  if (!A || !x || !b) {
    dense_content(S)->last_flag = SUNLS_MEM_NULL;
    return SUNLS_MEM_NULL;
  }
  scale(1.0, b, x);  // x = b, then solve in place, as SUNLinSolSolve_Dense does
  lu_solve(SM_COLS_D(A), SM_ROWS_D(A), dense_content(S)->pivots, dat(x));
  dense_content(S)->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

}  // namespace

void use_fast_vector_ops(N_Vector v) {
  N_Vector_Ops o = v->ops;
  o->nvgetarraypointer = array_pointer;
  o->nvlinearsum = linear_sum;
  o->nvconst = constant;
  o->nvprod = prod;
  o->nvdiv = div;
  o->nvscale = scale;
  o->nvabs = absolute;
  o->nvinv = inv;
  o->nvaddconst = add_const;
  o->nvdotprod = dot;
  o->nvmaxnorm = max_norm;
  o->nvwrmsnorm = wrms_norm;
  o->nvwrmsnormmask = wrms_norm_mask;
  o->nvmin = min_value;
  o->nvwl2norm = wl2_norm;
  o->nvl1norm = l1_norm;
  o->nvcompare = compare;
  o->nvinvtest = inv_test;
  o->nvconstrmask = constr_mask;
  o->nvminquotient = min_quotient;
  o->nvlinearcombination = linear_combination;
  o->nvscaleaddmulti = scale_add_multi;
  o->nvdotprodmulti = dot_prod_multi;
  o->nvlinearsumvectorarray = linear_sum_array;
  o->nvscalevectorarray = scale_array;
  o->nvconstvectorarray = const_array;
  o->nvwrmsnormvectorarray = wrms_norm_array;
  o->nvwrmsnormmaskvectorarray = wrms_norm_mask_array;
  o->nvdotprodlocal = dot;
  o->nvmaxnormlocal = max_norm;
  o->nvminlocal = min_value;
  o->nvl1normlocal = l1_norm;
  o->nvinvtestlocal = inv_test;
  o->nvconstrmasklocal = constr_mask;
  o->nvminquotientlocal = min_quotient;
  o->nvwsqrsumlocal = wsqr_sum;
  o->nvwsqrsummasklocal = wsqr_sum_mask;
}

void use_fast_matrix_ops(SUNMatrix A) {
  A->ops->zero = mat_zero;
  A->ops->copy = mat_copy;
  A->ops->scaleaddi = mat_scale_add_identity;
  A->ops->matvec = mat_vec;
  A->ops->clone = mat_clone;
}

void use_fast_dense_solver(SUNLinearSolver S) {
  S->ops->setup = dense_setup;
  S->ops->solve = dense_solve;
}

}  // namespace vibrodrill::detail
