#pragma once
// Optimised kernels under the SUNDIALS objects a run uses. Private header.
//
// Why: Debian 12's SUNDIALS 6.4.1 shared libraries are compiled without optimisation (-O0: every local lives on
// the stack; `objdump -d libsundials_cvode.so.6.4.1` shows it). On a 4-state system the vector kernels, not the
// right-hand side, dominate a step: a 4-element N_VLinearSum costs about 100 instructions. SUNDIALS reaches
// every vector, matrix and dense-solver kernel through an ops table that an application may fill in itself, so
// these functions point the tables of a serial N_Vector, a dense SUNMatrix and a dense SUNLinearSolver at the
// same algorithms compiled here at -O3. Each kernel reproduces the library's own arithmetic, operation for
// operation and with the same special cases (N_VLinearSum_Serial's a = +-1 branches, the generic fallbacks of
// the fused operations, SUNDlsMat_denseGETRF/GETRS), so results are bitwise those of the library's kernels;
// tests/cpp/test_kernels.cpp checks that kernel by kernel, and the integrator's results are unchanged.
//
// They are written against SUNDIALS 6.4: the layouts of its ops tables and of the dense solver's content, and
// the arithmetic of its kernels, none of which the library promises to keep. Built only with the CMake option
// VIBRODRILL_FAST_KERNELS (on by default when the SUNDIALS found is 6.4.x); sundials/library.cpp is the one
// place that installs them.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#if SUNDIALS_VERSION_MAJOR != 6 || SUNDIALS_VERSION_MINOR != 4
#error "vibrodrill's fast kernels reproduce SUNDIALS 6.4 internals and this SUNDIALS is another version:" \
    "configure with -DVIBRODRILL_FAST_KERNELS=OFF to build with the library's own kernels"
#endif

namespace vibrodrill::detail {

/// Point a serial vector's ops at the optimised kernels; clones (N_VClone copies the table) inherit them.
void use_fast_vector_ops(N_Vector v);
/// Point a dense matrix's ops (zero, copy, scale-add-identity, matvec, clone) at the optimised kernels.
void use_fast_matrix_ops(SUNMatrix A);
/// Point a SUNLinSol_Dense solver's setup (LU with partial pivoting) and solve at the optimised kernels.
void use_fast_dense_solver(SUNLinearSolver S);

}  // namespace vibrodrill::detail
