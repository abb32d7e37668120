#pragma once
// The contact loop: walks the neighbour list, calls the contact law (contact_law.hpp) for each
// touching pair, and accumulates forces and torques. One loop, independent of the law's details.
// Threads split the rows; each thread after the first accumulates into its own buffer, and the
// buffers are summed in a fixed order, so results are deterministic for a given thread count.
#include <vector>

#include "dem/box.hpp"
#include "dem/contact_kernel.hpp"
#include "dem/contact_law.hpp"
#include "dem/grain_motion.hpp"
#include "dem/grains.hpp"
#include "dem/neighbour_list.hpp"

namespace gouge::dem {

/// Per-thread force buffers, reused between steps, and the kernel that walks the list
/// (contact_kernel.hpp; all kernels give bitwise the same result, so it is not part of the state).
struct ForceWorkspace {
  std::vector<std::vector<double>> fx, fy, torque;
  ContactKernel kernel = resolve_kernel(ContactKernel::automatic);
  std::vector<double> record_storage;  ///< the avx512 kernel's grain records (and alignment slack)
  /// The 64-byte aligned records of n grains inside record_storage (sized by prepare_records).
  double* records();
};

/// Sizes the grain records for n grains (outside any parallel region).
void prepare_records(ForceWorkspace& workspace, std::size_t n);

/// Forces of every listed pair, kept only when asked (for stress measurements).
struct ContactRecord {
  std::vector<double> fx, fy;  ///< force on the lower-index grain i of each entry; 0 if apart
};

struct ContactSummary {
  double max_overlap = 0.0;  ///< largest delta / (R_i + R_j) over contacts, for blow-up checks
  std::size_t contacts = 0;
};

/// What the caller of team_contact_forces has done already (before the team's last barrier).
struct TeamReady {
  bool records_packed = false;  ///< every grain's kernel record is current
  bool forces_zeroed = false;   ///< every grain's force and torque is zero
};

/// Inside a parallel team of list.thread_rows.size() - 1 threads (called by every member):
/// zero, accumulate the member's rows (member 0 into the grains, the others into their
/// buffers), one barrier, then sum the buffers into the member's own share of the grains. On return only that share is
/// final: the caller needs a barrier before reading other shares or calling this again (shares: share_begin). The
/// positions must be final (a barrier) before the call, and the workspace prepared for the team (prepare_workspace).
/// compute_contact_forces with several threads is one team calling this. A record must be
/// sized beforehand. The avx512 kernel reads the grains' records: each member packs its share
/// (and the team meets at a barrier) unless `ready` says the caller has packed them all; member
/// 0 zeroes the grains' forces unless the caller has (move_grains does both).
ContactSummary team_contact_forces(const LinearSpringDashpot& law, double dt, const Box& box, Grains& grains,
                                   NeighbourList& list, ForceWorkspace& workspace, int member,
                                   ContactRecord* record = nullptr, TeamReady ready = {});

/// The first grain of a member's share (share m is [share_begin(m), share_begin(m + 1))): the
/// grains whose force sums, kicks and drift the member takes. Member 0 takes a larger share,
/// since every other member also sums its own buffer into its share: with weight 1.5 against 1
/// the two members of a team of 2 finish together on the paper's scene. Which member takes a
/// grain changes no number (those steps are per grain); only thread_rows orders the sums.
std::size_t share_begin(std::size_t n, int parts, int member);

/// Sizes the per-member buffers for a team of `parts` (outside the parallel region).
void prepare_workspace(ForceWorkspace& workspace, int parts);

/// One thread: the forces of every listed pair, as team_contact_forces with a team of one
/// (forces zeroed beforehand, records packed unless `records_packed` is false), then the drag
/// damp_range(background_damping) when it is positive, and, fused
/// into the same sweep, move_grains(pass) on every free grain as soon as its force is final:
/// the rows go in chunks, and after a chunk's rows no later row reaches its grains (partners
/// follow their row, j > i), so each grain takes its kicks and drift while its data is still
/// in cache. The same operations in the same order as the two calls one after the other, so
/// the same bits. The largest squared move (move_grains' result) is stored in `moved_sq`.
ContactSummary contact_forces_then_move(const LinearSpringDashpot& law, double dt, const Box& box, Grains& grains,
                                        NeighbourList& list, ForceWorkspace& workspace, bool records_packed,
                                        double background_damping, const MotionPass& pass, double& moved_sq);

/// The free grains each member of a team takes in its fused sweep (team_sweep_then_move), from
/// the list's split (thread_rows): those of its own rows [thread_rows[m], thread_rows[m + 1]),
/// in two ranges. Its band [band_begin, own_begin) is also reached by an earlier member's rows,
/// so their forces are final only once the team has met; the rest [own_begin, own_end) only its
/// own rows reach, so each is final as soon as the member's sweep has passed it. Member 0 has
/// no band.
struct TeamGrains {
  std::vector<std::size_t> band_begin, own_begin, own_end;
};
TeamGrains team_grains(const NeighbourList& list, std::size_t free_count);

/// Inside a team (every member calls it; no barrier inside): member m's rows in chunks, member 0
/// into the grains and the others into their buffers, with the drag (when positive) and, when
/// `pass` is given, move_grains(*pass) on each of its own grains (TeamGrains) as soon as its
/// force is final (a buffer's sums moved into the grain first, as team_contact_forces' sums
/// do). Every grain's record must be current beforehand (avx512 kernel), and every member's
/// positions final (a barrier). The largest squared move goes to `moved_sq`.
ContactSummary team_sweep_then_move(const LinearSpringDashpot& law, double dt, const Box& box, Grains& grains,
                                    NeighbourList& list, ForceWorkspace& workspace, int member, const TeamGrains& split,
                                    double background_damping, const MotionPass* pass, double& moved_sq);

/// After every member's sweep (a barrier): member m's band takes the buffers' sums, in part
/// order, then the drag and (when `pass`) its move. Returns the band's largest squared move.
double team_band_then_move(Grains& grains, const Box& box, ForceWorkspace& workspace, int member,
                           const TeamGrains& split, double background_damping, const MotionPass* pass);

/// After every member's sweep (a barrier), on one member: the wall grains take the buffers'
/// sums, in part order (the buffers are all zeros again once the bands are summed too).
void team_wall_forces(Grains& grains, const NeighbourList& list, ForceWorkspace& workspace);

/// Zero the forces and torques, then add every contact's (Eqs. 1-2). Springs advance by dt.
ContactSummary compute_contact_forces(const LinearSpringDashpot& law, double dt, const Box& box, Grains& grains,
                                      NeighbourList& list, ForceWorkspace& workspace, int threads,
                                      ContactRecord* record = nullptr);

}  // namespace gouge::dem
