#pragma once
// RAII owners for SUNDIALS objects and the one check() every SUNDIALS return code goes through.
#include <ida/ida.h>
#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "continuum/serial_vector.hpp"

namespace gouge::continuum {

/// A SUNDIALS call that failed, with its flag.
struct SolverError : std::runtime_error {
  int flag;
  SolverError(const std::string& call, int code)
      : std::runtime_error(call + " failed with SUNDIALS flag " + std::to_string(code)), flag(code) {}
};

inline void check(int flag, const char* call) {
  if (flag < 0) throw SolverError(call, flag);
}

class Context {
 public:
  Context() { check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create"); }
  ~Context() { SUNContext_Free(&ctx_); }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  operator SUNContext() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

struct VectorDeleter {
  void operator()(_generic_N_Vector* v) const { N_VDestroy(v); }
};
using Vector = std::unique_ptr<_generic_N_Vector, VectorDeleter>;
inline Vector make_vector(long length, SUNContext ctx) {
  N_Vector v = new_serial_vector(length, ctx);
  if (!v) throw SolverError("N_VNew_Serial", -1);
  return Vector(v);
}
inline double* data(const Vector& v) { return N_VGetArrayPointer(v.get()); }

struct MatrixDeleter {
  void operator()(_generic_SUNMatrix* m) const { SUNMatDestroy(m); }
};
using Matrix = std::unique_ptr<_generic_SUNMatrix, MatrixDeleter>;

struct LinearSolverDeleter {
  void operator()(_generic_SUNLinearSolver* s) const { SUNLinSolFree(s); }
};
using LinearSolver = std::unique_ptr<_generic_SUNLinearSolver, LinearSolverDeleter>;

struct KinsolDeleter {
  void operator()(void* mem) const { KINFree(&mem); }
};
using KinsolMemory = std::unique_ptr<void, KinsolDeleter>;

struct IdaDeleter {
  void operator()(void* mem) const { IDAFree(&mem); }
};
using IdaMemory = std::unique_ptr<void, IdaDeleter>;

}  // namespace gouge::continuum
