#include "sundials/library.hpp"

#include <fstream>
#include <string>

#include <arkode/arkode_erkstep.h>
#include <dlfcn.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "vibrodrill/errors.hpp"
#include "vibrodrill/integrator.hpp"

namespace vibrodrill::detail {
namespace {

template <class Ptr>
Ptr made(Ptr object, const char* what, const char* call) {
  if (!object) throw SolverError(what, 0, "", call, "");
  return object;
}

}  // namespace

Library::Library() {
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0)
    throw SolverError("SUNContext_Create failed", 0, "", "SUNContext_Create", "");
  ctx_.reset(ctx);
}

VectorPtr Library::vector(sunindextype n) const {
  VectorPtr v = made(VectorPtr(N_VNew_Serial(n, ctx_.get())), "N_VNew_Serial failed", "N_VNew_Serial");
  // The fused operations (N_VLinearCombination for the stage sums, N_VScaleAddMulti, ...) in one pass over the
  // vector instead of the generic fallback's chain of N_VLinearSum calls: the same operations in the same order,
  // so bitwise the same results (the 28 hashes of tests/python/core/test_bitwise.py), and 1.01-1.07x faster
  // runs (docs/performance.md, section 13). The integrators' clones inherit the setting.
  if (N_VEnableFusedOps_Serial(v.get(), SUNTRUE) != 0)
    throw SolverError("N_VEnableFusedOps_Serial failed", 0, "", "N_VEnableFusedOps_Serial", "");
  return v;
}

MatrixPtr Library::dense_matrix(sunindextype n) const {
  return made(MatrixPtr(SUNDenseMatrix(n, n, ctx_.get())), "dense matrix or solver creation failed",
              "SUNDenseMatrix");
}

LinearSolverPtr Library::dense_solver(N_Vector y, SUNMatrix A) const {
  return made(LinearSolverPtr(SUNLinSol_Dense(y, A, ctx_.get())), "dense matrix or solver creation failed",
              "SUNLinSol_Dense");
}

}  // namespace vibrodrill::detail

namespace vibrodrill {

std::string sundials_library() {
  Dl_info info{};
  // ERKStepCreate lives in libsundials_arkode: the loader says which file it mapped it from.
  if (dladdr(reinterpret_cast<void*>(&ERKStepCreate), &info) == 0 || info.dli_fname == nullptr) return "";
  return info.dli_fname;
}

std::string sundials_build() {
  // scripts/build_sundials.sh installs a stamp beside lib/: its first line names the build. What was loaded
  // decides, not what was linked: LD_LIBRARY_PATH, for one, puts the system's library under the same binary.
  const std::string lib = sundials_library();
  const auto slash = lib.rfind('/');
  if (slash != std::string::npos) {
    std::ifstream stamp(lib.substr(0, slash) + "/../vibrodrill-build.txt");
    std::string first;
    if (stamp && std::getline(stamp, first) && !first.empty()) return first;
  }
  return std::string("system ") + SUNDIALS_VERSION;
}

}  // namespace vibrodrill
