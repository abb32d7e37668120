#pragma once
// The contact loop's kernels: how the entries of the neighbour list are walked. Both compute
// Eqs. 1-2 with the same operations in the same order, so they give bitwise the same forces,
// torques and springs (tests/dem/contact_kernel_test.cpp):
//   scalar   one entry at a time, row by row (any CPU);
//   avx512   eight entries at a time over the flat list, branch-free with masked lanes; the
//            forces are added to the grains one entry at a time in list order, so every sum is
//            taken in the scalar order. Needs AVX-512F/DQ, checked at run time.
// Neither uses fused multiply-add (the library is built with -ffp-contract=off), which is what
// keeps the two, and builds for other CPUs, identical.
#include <cstddef>
#include <cstdint>
#include <string>

#include "dem/contact_law.hpp"

namespace gouge::dem {

enum class ContactKernel { automatic, scalar, avx512 };

/// True when this CPU runs the avx512 kernel.
bool avx512_available();
/// The kernel `automatic` stands for on this CPU.
ContactKernel resolve_kernel(ContactKernel requested);
/// "scalar" / "avx512" / "automatic".
std::string kernel_name(ContactKernel kernel);
/// Parses a kernel name; throws std::invalid_argument naming the allowed values.
ContactKernel parse_kernel(const std::string& name);

/// The avx512 kernel reads each grain as one 64-byte record (one cache line, loaded whole and
/// transposed, instead of seven gathers from separate arrays).
namespace record_field {
enum : unsigned { x, y, radius, inv_contact_mass, vx, vy, omega, unused, size };
}

/// Writes the records of grains [lo, hi) into `records` (record_field::size doubles a grain,
/// 64-byte aligned).
void pack_grain_records(const double* x, const double* y, const double* radius, const double* inv_contact_mass,
                        const double* vx, const double* vy, const double* omega, std::size_t lo, std::size_t hi,
                        double* records);

/// What a kernel reads and writes over a range of list entries (raw arrays, so that the
/// vector code depends on nothing but them).
struct KernelInputs {
  const double* records;         ///< pack_grain_records of every grain
  const std::uint32_t* row;      ///< grain i of each entry
  const std::uint32_t* partner;  ///< grain j of each entry
  double* spring;                ///< lambda of each entry, updated
  double box_length;
  double dt;
  /// The same fields as separate arrays (record_field order, radius and inverse contact mass
  /// included; `grains` long): a block whose rows lie within 8 consecutive grains reads its
  /// grains i from them, one vector load and one lane permutation a field, instead of eight
  /// records and their transposition.
  const double* fields[record_field::unused] = {};
  std::size_t grains = 0;
  const double* pair_mass = nullptr;  ///< each entry's effective mass (NeighbourList::pair_mass)
};
struct KernelOutputs {
  double *fx, *fy, *torque;       ///< accumulated into (not zeroed)
  double *record_fx, *record_fy;  ///< force on i of each entry, or null
};
struct KernelResult {
  double max_overlap = 0.0;
  std::size_t contacts = 0;
};

/// Entries [begin, end) by the avx512 kernel. Only to be called when avx512_available().
KernelResult avx512_contact_entries(const LinearSpringDashpot& law, const KernelInputs& in, std::uint32_t begin,
                                    std::uint32_t end, const KernelOutputs& out);

}  // namespace gouge::dem
