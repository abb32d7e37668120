#pragma once
// gouge's serial N_Vector: SUNDIALS's serial layout (content, NV_DATA_S, the SERIAL id, so the
// band and dense solvers accept it), with every operation KINSOL and IDA call compiled here,
// with the project's optimisation, instead of in the installed libsundials_nvecserial (Debian
// builds SUNDIALS 6.4 without optimisation: its vector operations keep every local on the
// stack). Clones inherit the operations (N_VCloneEmpty copies the table). Reductions are taken
// over four interleaved partial sums, so they vectorise; they agree with the library's
// sequential sums to rounding.
#include <sundials/sundials_context.h>
#include <sundials/sundials_nvector.h>

namespace gouge::continuum {

/// A serial vector of `length` values (uninitialised) with gouge's operations; nullptr when
/// SUNDIALS cannot allocate it.
N_Vector new_serial_vector(long length, SUNContext ctx);

/// Installs gouge's operations on an existing serial vector (what new_serial_vector does).
void install_serial_operations(N_Vector v);

}  // namespace gouge::continuum
