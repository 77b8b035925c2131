#pragma once
// The C callbacks handed to SUNDIALS; their user data is the run's CallbackContext. Private header.
// None lets an exception reach the C library: each catches everything, stashes it in the context and returns -1,
// and the stepper rethrows it after the library returns.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_matrix.h>

namespace vibrodrill::detail {

/// dy/dt in the current mode, with the energy powers and the variational equations when integrated. Returns 1
/// (recoverable: the library retries with a smaller step) for a non-finite state or derivative.
int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* context);
/// The analytic Jacobian of rhs_callback (dense), for BDF's Newton iteration.
int jacobian_callback(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* context, N_Vector, N_Vector,
                      N_Vector);
/// The root functions: the active primary guards, then (with companions) each one's negated time derivative.
int root_callback(sunrealtype t, N_Vector y, sunrealtype* gout, void* context);
/// Keeps the library's error message for the SolverError that follows.
void error_callback(int code, const char* module, const char* function, char* message, void* context);

}  // namespace vibrodrill::detail
