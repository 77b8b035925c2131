// The optimised kernels under SUNDIALS (cpp/src/sundials/fast_kernels.hpp) against the library's own: every vector,
// fused, matrix and dense-LU operation the solvers use gives bitwise the library's result, including the special
// coefficients (+-1, 0, a = +-b) of N_VLinearSum and outputs that alias inputs.
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cstring>
#include <functional>
#include <random>
#include <vector>

#include "sundials/fast_kernels.hpp"
#include "reference/problems.hpp"
#include "vibrodrill/integrator.hpp"

namespace {

using vibrodrill::detail::use_fast_dense_solver;
using vibrodrill::detail::use_fast_matrix_ops;
using vibrodrill::detail::use_fast_vector_ops;

constexpr sunindextype kN = 7;

struct Ctx {
  SUNContext ctx = nullptr;
  Ctx() { SUNContext_Create(nullptr, &ctx); }
  ~Ctx() { SUNContext_Free(&ctx); }
};

// The same operation on library vectors and on optimised vectors with the same data.
class Twin {
 public:
  Twin(SUNContext ctx, int count, unsigned seed) {
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    for (int k = 0; k < count; ++k) {
      N_Vector a = N_VNew_Serial(kN, ctx), b = N_VNew_Serial(kN, ctx);
      use_fast_vector_ops(b);
      for (sunindextype i = 0; i < kN; ++i) {
        // zeros and exact +-1 exercise the branches (invtest, minquotient, constrmask)
        const double v = (i == 2 && k % 2 == 0) ? 0.0 : (i == 4 ? (k % 3 == 0 ? 1.0 : -1.5) : u(gen));
        NV_Ith_S(a, i) = NV_Ith_S(b, i) = v;
      }
      lib.push_back(a), fast.push_back(b);
    }
  }
  ~Twin() {
    for (auto v : lib) N_VDestroy(v);
    for (auto v : fast) N_VDestroy(v);
  }
  Twin(const Twin&) = delete;
  Twin& operator=(const Twin&) = delete;
  void expect_same(const char* what) const {
    for (std::size_t k = 0; k < lib.size(); ++k)
      EXPECT_EQ(0, std::memcmp(NV_DATA_S(lib[k]), NV_DATA_S(fast[k]), kN * sizeof(double)))
          << what << ": vector " << k << " differs";
  }
  std::vector<N_Vector> lib, fast;
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(FastKernels, ClonesInheritTheOptimisedOps) {
  Ctx c;
  N_Vector v = N_VNew_Serial(kN, c.ctx);
  use_fast_vector_ops(v);
  N_Vector w = N_VClone(v);
  EXPECT_EQ(v->ops->nvlinearsum, w->ops->nvlinearsum);
  // The equivalence rests on this: a library vector leaves the fused ops unset, so the library runs the generic
  // fallbacks, which the optimised fused ops reproduce (not the library's own fused kernels, which differ).
  N_Vector plain = N_VNew_Serial(kN, c.ctx);
  EXPECT_EQ(plain->ops->nvlinearcombination, nullptr);
  EXPECT_EQ(plain->ops->nvscaleaddmulti, nullptr);
  EXPECT_EQ(plain->ops->nvlinearsumvectorarray, nullptr);
  N_VDestroy(plain);
  N_VDestroy(w);
  N_VDestroy(v);
}

TEST(FastKernels, LinearSumEveryCoefficientCaseAndAliasing) {
  Ctx c;
  const double coef[] = {1.0, -1.0, 0.0, 2.5, -2.5, 0.3};
  for (double a : coef)
    for (double b : coef)
      for (int alias = 0; alias < 3; ++alias) {  // z distinct, z == x, z == y
        Twin t(c.ctx, 3, 11);
        auto run = [&](std::vector<N_Vector>& v) {
          N_Vector z = alias == 0 ? v[2] : (alias == 1 ? v[0] : v[1]);
          N_VLinearSum(a, v[0], b, v[1], z);
        };
        run(t.lib), run(t.fast);
        t.expect_same("N_VLinearSum");
      }
}

TEST(FastKernels, ElementwiseOperations) {
  Ctx c;
  using Op = std::function<void(std::vector<N_Vector>&)>;
  const std::vector<std::pair<const char*, Op>> ops = {
      {"Const", [](auto& v) { N_VConst(0.7, v[0]); }},
      {"Prod", [](auto& v) { N_VProd(v[0], v[1], v[2]); }},
      {"Div", [](auto& v) { N_VDiv(v[0], v[1], v[2]); }},
      {"Scale", [](auto& v) { N_VScale(3.1, v[0], v[2]); }},
      {"Scale(1)", [](auto& v) { N_VScale(1.0, v[0], v[2]); }},
      {"Scale(-1)", [](auto& v) { N_VScale(-1.0, v[0], v[2]); }},
      {"Scale in place", [](auto& v) { N_VScale(-0.2, v[0], v[0]); }},
      {"Abs", [](auto& v) { N_VAbs(v[0], v[2]); }},
      {"Inv", [](auto& v) { N_VInv(v[1], v[2]); }},
      {"AddConst", [](auto& v) { N_VAddConst(v[0], -0.4, v[2]); }},
      {"Compare", [](auto& v) { N_VCompare(1.0, v[0], v[2]); }},
  };
  for (const auto& [name, op] : ops) {
    Twin t(c.ctx, 3, 5);
    op(t.lib), op(t.fast);
    t.expect_same(name);
  }
}

TEST(FastKernels, Reductions) {
  Ctx c;
  Twin t(c.ctx, 4, 7);
  auto& L = t.lib;
  auto& F = t.fast;
  N_VAbs(L[1], L[1]), N_VAbs(F[1], F[1]);  // weights >= 0
  EXPECT_TRUE(same_bits(N_VDotProd(L[0], L[1]), N_VDotProd(F[0], F[1])));
  EXPECT_TRUE(same_bits(N_VMaxNorm(L[0]), N_VMaxNorm(F[0])));
  EXPECT_TRUE(same_bits(N_VWrmsNorm(L[0], L[1]), N_VWrmsNorm(F[0], F[1])));
  EXPECT_TRUE(same_bits(N_VWrmsNormMask(L[0], L[1], L[3]), N_VWrmsNormMask(F[0], F[1], F[3])));
  EXPECT_TRUE(same_bits(N_VMin(L[0]), N_VMin(F[0])));
  EXPECT_TRUE(same_bits(N_VWL2Norm(L[0], L[1]), N_VWL2Norm(F[0], F[1])));
  EXPECT_TRUE(same_bits(N_VL1Norm(L[0]), N_VL1Norm(F[0])));
  EXPECT_TRUE(same_bits(N_VMinQuotient(L[0], L[2]), N_VMinQuotient(F[0], F[2])));  // L[2] has a zero
  EXPECT_TRUE(same_bits(N_VWSqrSumLocal(L[0], L[1]), N_VWSqrSumLocal(F[0], F[1])));
  EXPECT_EQ(N_VInvTest(L[0], L[3]), N_VInvTest(F[0], F[3]));  // L[0] has a zero: false
  EXPECT_FALSE(N_VInvTest(F[0], F[3]));
  EXPECT_EQ(N_VConstrMask(L[1], L[0], L[2]), N_VConstrMask(F[1], F[0], F[2]));
  t.expect_same("InvTest / ConstrMask outputs");
}

TEST(FastKernels, FusedOperationsEqualTheLibraryFallbacksEvenWhenAliased) {
  Ctx c;
  double coef[] = {1.0, -0.5, -1.0, 2.0, 1.0, 0.25};
  for (int alias = 0; alias < 3; ++alias) {  // z distinct, z == X[0], z == X[2]
    Twin t(c.ctx, 7, 3);
    auto run = [&](std::vector<N_Vector>& v) {
      N_Vector X[6] = {v[0], v[1], v[2], v[3], v[4], v[5]};
      N_Vector z = alias == 0 ? v[6] : (alias == 1 ? v[0] : v[2]);
      N_VLinearCombination(6, coef, X, z);
    };
    run(t.lib), run(t.fast);
    t.expect_same("N_VLinearCombination");
  }
  for (int alias = 0; alias < 2; ++alias) {  // Z distinct from Y, Z == Y
    Twin t(c.ctx, 7, 9);
    auto run = [&](std::vector<N_Vector>& v) {
      N_Vector Y[3] = {v[1], v[2], v[3]}, Z[3] = {v[4], v[5], v[6]};
      N_VScaleAddMulti(3, coef + 1, v[0], Y, alias ? Y : Z);
    };
    run(t.lib), run(t.fast);
    t.expect_same("N_VScaleAddMulti");
  }
  Twin t(c.ctx, 6, 13);
  auto run = [&](std::vector<N_Vector>& v, double* d, double* nrm) {
    N_Vector X[2] = {v[0], v[1]}, Y[2] = {v[2], v[3]}, Z[2] = {v[4], v[5]};
    N_VDotProdMulti(2, v[0], Y, d);
    N_VLinearSumVectorArray(2, 0.3, X, -1.0, Y, Z);
    N_VScaleVectorArray(2, coef, X, Z);
    N_VWrmsNormVectorArray(2, X, Y, nrm);
    N_VWrmsNormMaskVectorArray(2, X, Y, v[2], nrm + 2);
    N_VConstVectorArray(2, 4.5, Y);
  };
  double d_lib[2], d_fast[2], n_lib[4], n_fast[4];
  run(t.lib, d_lib, n_lib), run(t.fast, d_fast, n_fast);
  t.expect_same("vector-array operations");
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(same_bits(d_lib[i], d_fast[i]));
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(same_bits(n_lib[i], n_fast[i]));
}

// Dense matrix ops and the LU solve of a system like CVODE's Newton matrix I - gamma J with a large gamma (rows
// swap under partial pivoting), and one made singular by a zero column.
TEST(FastKernels, DenseMatrixAndLuSolveMatchTheLibrary) {
  Ctx c;
  std::mt19937 gen(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (bool singular : {false, true}) {
    SUNMatrix A[2], B[2];
    SUNLinearSolver S[2];
    N_Vector x[2], b[2];
    for (int k = 0; k < 2; ++k) {
      A[k] = SUNDenseMatrix(kN, kN, c.ctx);
      x[k] = N_VNew_Serial(kN, c.ctx), b[k] = N_VNew_Serial(kN, c.ctx);
      S[k] = SUNLinSol_Dense(x[k], A[k], c.ctx);
    }
    use_fast_matrix_ops(A[1]);
    use_fast_dense_solver(S[1]);
    use_fast_vector_ops(x[1]), use_fast_vector_ops(b[1]);
    for (sunindextype j = 0; j < kN; ++j)
      for (sunindextype i = 0; i < kN; ++i) SM_ELEMENT_D(A[0], i, j) = SM_ELEMENT_D(A[1], i, j) = u(gen);
    for (sunindextype i = 0; i < kN; ++i) NV_Ith_S(b[0], i) = NV_Ith_S(b[1], i) = u(gen);
    int setup[2], solve[2];
    for (int k = 0; k < 2; ++k) {
      B[k] = SUNMatClone(A[k]);
      SUNMatCopy(A[k], B[k]);
      SUNMatMatvec(B[k], b[k], x[k]);  // x = A b
      SUNMatScaleAddI(-50.0, A[k]);    // A = I - 50 A: not diagonally dominant, so pivoting swaps rows
      if (singular)
        for (sunindextype i = 0; i < kN; ++i) SM_ELEMENT_D(A[k], i, 3) = 0.0;
      setup[k] = SUNLinSolSetup(S[k], A[k]);
      solve[k] = singular ? 0 : SUNLinSolSolve(S[k], A[k], x[k], b[k], 0.0);
    }
    EXPECT_EQ(setup[0], setup[1]);
    EXPECT_EQ(solve[0], solve[1]);
    EXPECT_EQ(SUNLinSolLastFlag(S[0]), SUNLinSolLastFlag(S[1]));
    if (singular) {
      EXPECT_EQ(setup[1], SUNLS_LUFACT_FAIL);
      EXPECT_EQ(SUNLinSolLastFlag(S[1]), 4);  // the zero pivot in column 3 (1-based 4)
    }
    const auto* p0 = static_cast<SUNLinearSolverContent_Dense>(S[0]->content)->pivots;
    const auto* p1 = static_cast<SUNLinearSolverContent_Dense>(S[1]->content)->pivots;
    bool swapped = false;
    for (sunindextype k = 0; k < (singular ? 3 : kN); ++k) {
      EXPECT_EQ(p0[k], p1[k]) << "pivot " << k;
      swapped = swapped || p1[k] != k;
    }
    EXPECT_TRUE(swapped) << "the test matrix must exercise row swaps";
    EXPECT_EQ(0, std::memcmp(SM_DATA_D(A[0]), SM_DATA_D(A[1]), kN * kN * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(SM_DATA_D(B[0]), SM_DATA_D(B[1]), kN * kN * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(NV_DATA_S(x[0]), NV_DATA_S(x[1]), kN * sizeof(double)));
    EXPECT_EQ(B[1]->ops->copy, A[1]->ops->copy);  // a clone keeps the optimised ops
    for (int k = 0; k < 2; ++k) {
      SUNLinSolFree(S[k]);
      SUNMatDestroy(A[k]), SUNMatDestroy(B[k]);
      N_VDestroy(x[k]), N_VDestroy(b[k]);
    }
  }
}

// Whole runs: the optimised kernels change nothing but the time (BDF with its dense LU, and Dormand-Prince),
// sampled, with impact, over 5 s from the paper's launch.
TEST(FastKernels, WholeRunsAreBitwiseThoseOfTheLibraryKernels) {
  using namespace vibrodrill;
  std::vector<double> t_eval;
  for (int i = 0; i <= 500; ++i) t_eval.push_back(0.01 * i);
  for (Method m : {Method::Bdf, Method::DormandPrince}) {
    Options o;
    o.method = m;
    Solution fast = simulate(reference::paper(true), o, 5.0, State{0, 0, 0, 0}, t_eval);
    o.optimised_kernels = false;
    Solution lib = simulate(reference::paper(true), o, 5.0, State{0, 0, 0, 0}, t_eval);
    ASSERT_EQ(fast.y.size(), lib.y.size());
    EXPECT_EQ(0, std::memcmp(fast.y.data(), lib.y.data(), fast.y.size() * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(fast.y_end.data(), lib.y_end.data(), 4 * sizeof(double)));
    EXPECT_EQ(fast.stats.steps, lib.stats.steps);
    EXPECT_EQ(fast.events.size(), lib.events.size());
  }
}

}  // namespace
