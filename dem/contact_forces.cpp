#include "dem/contact_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace gouge::dem {

namespace {

struct RowResult {
  double max_overlap = 0.0;
  std::size_t contacts = 0;
};

template <bool Record>
RowResult contact_rows(const LinearSpringDashpot& law, double dt, const Box& box, const Grains& g, NeighbourList& list,
                       std::uint32_t row_begin, std::uint32_t row_end, double* fx, double* fy, double* torque,
                       ContactRecord* record) {
  RowResult result;
  const double* x = g.x.data();
  const double* y = g.y.data();
  const double* vx = g.vx.data();
  const double* vy = g.vy.data();
  const double* w = g.omega.data();
  const double* rad = g.radius.data();
  const double* icm = g.inv_contact_mass.data();
  const double half_length = 0.5 * box.length;
  for (std::uint32_t i = row_begin; i < row_end; ++i) {
    const double xi = x[i], yi = y[i], ri = rad[i];
    double fxi = 0.0, fyi = 0.0, ti = 0.0;
    for (std::uint32_t k = list.start[i]; k < list.start[i + 1]; ++k) {
      const std::uint32_t j = list.partner[k];
      double dx = x[j] - xi;
      if (dx > half_length)
        dx -= box.length;
      else if (dx < -half_length)
        dx += box.length;
      const double dy = y[j] - yi;
      const double reach = ri + rad[j];
      const double dist_sq = dx * dx + dy * dy;
      if (dist_sq >= reach * reach) {
        list.spring[k] = 0.0;  // the contact is broken: its history starts afresh next time
        if constexpr (Record) record->fx[k] = record->fy[k] = 0.0;
        continue;
      }
      const double dist = std::sqrt(dist_sq);
      const double inv_dist = 1.0 / dist;
      const double nx = dx * inv_dist, ny = dy * inv_dist;
      const double overlap = reach - dist;
      const double dvx = vx[j] - vx[i], dvy = vy[j] - vy[i];
      const double normal_speed = dvx * nx + dvy * ny;
      // Lever arms to the contact point at the middle of the overlap: they add up to the
      // centre distance, so contact torques conserve angular momentum exactly.
      const double arm_i = ri - 0.5 * overlap, arm_j = rad[j] - 0.5 * overlap;
      const double tangential_speed = -dvx * ny + dvy * nx - (arm_i * w[i] + arm_j * w[j]);
      const double m_eff = effective_mass(icm[i], icm[j]);
      const double fn = normal_force(law, overlap, normal_speed, m_eff);
      const TangentialContact tc = tangential_force(law, list.spring[k], tangential_speed, dt, fn, m_eff);
      list.spring[k] = tc.displacement;
      // Force on i: -F_n n + F_t t, with t = (-n_y, n_x).
      const double fix = -fn * nx - tc.force * ny;
      const double fiy = -fn * ny + tc.force * nx;
      fxi += fix;
      fyi += fiy;
      ti += arm_i * tc.force;
      fx[j] -= fix;
      fy[j] -= fiy;
      torque[j] += arm_j * tc.force;
      if constexpr (Record) {
        record->fx[k] = fix;
        record->fy[k] = fiy;
      }
      result.max_overlap = std::max(result.max_overlap, overlap / reach);
      ++result.contacts;
    }
    fx[i] += fxi;
    fy[i] += fyi;
    torque[i] += ti;
  }
  return result;
}

void pack_records(const Grains& g, std::size_t lo, std::size_t hi, double* records) {
  pack_grain_records(g.x.data(), g.y.data(), g.radius.data(), g.inv_contact_mass.data(), g.vx.data(), g.vy.data(),
                     g.omega.data(), lo, hi, records);
}

/// Rows [row_begin, row_end) by the workspace's kernel (the avx512 one reads the grains'
/// records, packed beforehand, and the list's flat rows).
RowResult kernel_rows(const LinearSpringDashpot& law, double dt, const Box& box, const Grains& g, NeighbourList& list,
                      ContactKernel kernel, const double* records, std::uint32_t row_begin, std::uint32_t row_end,
                      double* fx, double* fy, double* torque, ContactRecord* record) {
  if (kernel == ContactKernel::avx512) {
    const KernelInputs in{
        records,
        list.row.data(),
        list.partner.data(),
        list.spring.data(),
        box.length,
        dt,
        {g.x.data(), g.y.data(), g.radius.data(), g.inv_contact_mass.data(), g.vx.data(), g.vy.data(), g.omega.data()},
        g.size(),
        list.pair_mass.data()};
    const KernelOutputs out{fx, fy, torque, record ? record->fx.data() : nullptr, record ? record->fy.data() : nullptr};
    const KernelResult r = avx512_contact_entries(law, in, list.start[row_begin], list.start[row_end], out);
    return {r.max_overlap, r.contacts};
  }
  return record ? contact_rows<true>(law, dt, box, g, list, row_begin, row_end, fx, fy, torque, record)
                : contact_rows<false>(law, dt, box, g, list, row_begin, row_end, fx, fy, torque, nullptr);
}

}  // namespace

namespace {

/// to[i] += from[i], from[i] = 0 for i in [lo, hi): one field of one buffer (a loop the
/// compiler vectorises: two arrays it knows apart).
void add_and_clear(double* __restrict to, double* __restrict from, std::size_t lo, std::size_t hi) {
  for (std::size_t i = lo; i < hi; ++i) {
    to[i] += from[i];
    from[i] = 0.0;
  }
}

/// The buffers of parts first .. last summed into grains [lo, hi) in part order, and cleared
/// (a buffer holds exact zeros where its part's rows do not reach: adding them changes no bit).
void sum_buffers(Grains& g, ForceWorkspace& ws, std::size_t first, std::size_t last, std::size_t lo, std::size_t hi) {
  for (std::size_t part = first; part <= last; ++part) {
    add_and_clear(g.fx.data(), ws.fx[part].data(), lo, hi);
    add_and_clear(g.fy.data(), ws.fy[part].data(), lo, hi);
    add_and_clear(g.torque.data(), ws.torque[part].data(), lo, hi);
  }
}

}  // namespace

ContactSummary team_contact_forces(const LinearSpringDashpot& law, double dt, const Box& box, Grains& g,
                                   NeighbourList& list, ForceWorkspace& ws, int member, ContactRecord* record,
                                   TeamReady ready) {
  const std::size_t n = g.size();
  const int parts = static_cast<int>(list.thread_rows.size()) - 1;
  const auto up = static_cast<std::size_t>(member);
  const std::size_t lo = share_begin(n, parts, member), hi = share_begin(n, parts, member + 1);
  const std::uint32_t b = list.thread_rows[up], e = list.thread_rows[up + 1];
  // Member 0 alone writes the grains' arrays, every other member only its own buffer, and
  // only between its first row and its reach (list.thread_reach), so no barrier is needed
  // before the rows (the caller's barrier orders the positions).
  double *fx = g.fx.data(), *fy = g.fy.data(), *tq = g.torque.data();
  if (member == 0) {
    if (!ready.forces_zeroed) {
      std::fill(g.fx.begin(), g.fx.end(), 0.0);
      std::fill(g.fy.begin(), g.fy.end(), 0.0);
      std::fill(g.torque.begin(), g.torque.end(), 0.0);
    }
  } else {
    // A buffer is all zeros between calls: the sums below clear what they read.
    for (auto* buffer : {&ws.fx[up], &ws.fy[up], &ws.torque[up]})
      if (buffer->size() != n) buffer->assign(n, 0.0);
    fx = ws.fx[up].data();
    fy = ws.fy[up].data();
    tq = ws.torque[up].data();
  }
  if (ws.kernel == ContactKernel::avx512 && !ready.records_packed) {  // every member packs its share
    pack_records(g, lo, hi, ws.records());
#pragma omp barrier
  }
  const RowResult r = kernel_rows(law, dt, box, g, list, ws.kernel, ws.records(), b, e, fx, fy, tq, record);
#pragma omp barrier
  // Each grain of the member's share takes the buffers of the parts that reach it, in part
  // order (the others hold exact zeros there), and clears them for the next call: the shares
  // cover every grain, so each buffer is all zeros again.
  for (int q = 1; q < parts; ++q) {
    const auto part = static_cast<std::size_t>(q);
    const std::size_t from = std::max<std::size_t>(lo, list.thread_rows[part]),
                      to = std::min<std::size_t>(hi, list.thread_reach[part]);
    if (from < to) sum_buffers(g, ws, part, part, from, to);
  }
  return {r.max_overlap, r.contacts};
}

ContactSummary contact_forces_then_move(const LinearSpringDashpot& law, double dt, const Box& box, Grains& g,
                                        NeighbourList& list, ForceWorkspace& ws, bool records_packed,
                                        double background_damping, const MotionPass& pass, double& moved_sq) {
  const std::size_t n = g.size();
  if (ws.kernel == ContactKernel::avx512 && !records_packed) pack_records(g, 0, n, ws.records());
  // Chunks of rows, a multiple of 8 (the vector pass moves grains eight at a time from a
  // multiple of 8): 256 rows hold ~800 entries, so the kernel's one partial block per chunk
  // adds ~1% to its blocks.
  constexpr std::size_t chunk = 256;
  ContactSummary sum;
  moved_sq = 0.0;
  std::size_t moved_up_to = 0;
  for (std::size_t r0 = 0; r0 < n; r0 += chunk) {
    const std::size_t r1 = std::min(n, r0 + chunk);
    const RowResult r = kernel_rows(law, dt, box, g, list, ws.kernel, ws.records(), static_cast<std::uint32_t>(r0),
                                    static_cast<std::uint32_t>(r1), g.fx.data(), g.fy.data(), g.torque.data(), nullptr);
    sum.max_overlap = std::max(sum.max_overlap, r.max_overlap);
    sum.contacts += r.contacts;
    // Grains below r1 are final: their own rows are done, and rows before r1 were the only
    // ones with them as partners.
    const std::size_t up_to = std::min(r1, g.free_count);
    if (up_to > moved_up_to) {
      if (background_damping > 0.0) damp_range(g, moved_up_to, up_to, background_damping);
      moved_sq = std::max(moved_sq, move_grains(g, box, moved_up_to, up_to, pass));
      moved_up_to = up_to;
    }
  }
  return sum;
}

TeamGrains team_grains(const NeighbourList& list, std::size_t free_count) {
  const std::size_t parts = list.thread_rows.size() - 1;
  TeamGrains t;
  t.band_begin.resize(parts);
  t.own_begin.resize(parts);
  t.own_end.resize(parts);
  std::size_t reached = 0;  // one past the largest free grain an earlier member's rows reach
  for (std::size_t p = 0; p < parts; ++p) {
    const std::size_t first = list.thread_rows[p], end = list.thread_rows[p + 1];
    t.band_begin[p] = std::min(first, free_count);
    t.own_end[p] = std::min(end, free_count);
    t.own_begin[p] = std::clamp(reached, t.band_begin[p], t.own_end[p]);
    for (std::uint32_t k = list.start[first]; k < list.start[end]; ++k)
      if (list.partner[k] < free_count) reached = std::max<std::size_t>(reached, list.partner[k] + 1);
    reached = std::max(reached, t.own_end[p]);
  }
  return t;
}

ContactSummary team_sweep_then_move(const LinearSpringDashpot& law, double dt, const Box& box, Grains& g,
                                    NeighbourList& list, ForceWorkspace& ws, int member, const TeamGrains& split,
                                    double background_damping, const MotionPass* pass, double& moved_sq) {
  const std::size_t n = g.size();
  const auto up = static_cast<std::size_t>(member);
  double *fx = g.fx.data(), *fy = g.fy.data(), *tq = g.torque.data();
  if (member > 0) {
    for (auto* buffer : {&ws.fx[up], &ws.fy[up], &ws.torque[up]})
      if (buffer->size() != n) buffer->assign(n, 0.0);
    fx = ws.fx[up].data();
    fy = ws.fy[up].data();
    tq = ws.torque[up].data();
  }
  // Chunks as in contact_forces_then_move, their ends at multiples of 256 rows.
  constexpr std::size_t chunk = 256;
  const std::size_t b = list.thread_rows[up], e = list.thread_rows[up + 1];
  ContactSummary sum;
  double moved = 0.0;  // kept here, stored once: moved_sq's line is shared with the other members'
  std::size_t final_up_to = split.own_begin[up];
  for (std::size_t r0 = b; r0 < e;) {
    const std::size_t r1 = std::min(e, (r0 / chunk + 1) * chunk);
    const RowResult r = kernel_rows(law, dt, box, g, list, ws.kernel, ws.records(), static_cast<std::uint32_t>(r0),
                                    static_cast<std::uint32_t>(r1), fx, fy, tq, nullptr);
    sum.max_overlap = std::max(sum.max_overlap, r.max_overlap);
    sum.contacts += r.contacts;
    // The member's own grains below r1 are final: no row of another member reaches them, and
    // rows before r1 are the only ones of its own that do.
    const std::size_t up_to = std::min(r1, split.own_end[up]);
    if (up_to > final_up_to) {
      if (member > 0) sum_buffers(g, ws, up, up, final_up_to, up_to);  // only its own buffer holds them
      if (background_damping > 0.0) damp_range(g, final_up_to, up_to, background_damping);
      if (pass) moved = std::max(moved, move_grains(g, box, final_up_to, up_to, *pass));
      final_up_to = up_to;
    }
    r0 = r1;
  }
  moved_sq = moved;
  return sum;
}

double team_band_then_move(Grains& g, const Box& box, ForceWorkspace& ws, int member, const TeamGrains& split,
                           double background_damping, const MotionPass* pass) {
  const auto up = static_cast<std::size_t>(member);
  const std::size_t lo = split.band_begin[up], hi = split.own_begin[up];
  if (lo >= hi) return 0.0;
  // Only the rows of members up to this one reach the band.
  sum_buffers(g, ws, 1, up, lo, hi);
  if (background_damping > 0.0) damp_range(g, lo, hi, background_damping);
  return pass ? move_grains(g, box, lo, hi, *pass) : 0.0;
}

void team_wall_forces(Grains& g, const NeighbourList& list, ForceWorkspace& ws) {
  const std::size_t parts = list.thread_rows.size() - 1;
  if (parts > 1) sum_buffers(g, ws, 1, parts - 1, g.free_count, g.size());
}

std::size_t share_begin(std::size_t n, int parts, int member) {
  if (member <= 0) return 0;
  if (member >= parts) return n;
  const double first = 1.5, total = first + (parts - 1);
  return std::min(n, static_cast<std::size_t>(static_cast<double>(n) * (first + (member - 1)) / total));
}

double* ForceWorkspace::records() {
  const auto at = reinterpret_cast<std::uintptr_t>(record_storage.data());
  return record_storage.data() + ((64 - at % 64) % 64) / sizeof(double);
}

void prepare_records(ForceWorkspace& ws, std::size_t n) {
  if (ws.kernel != ContactKernel::avx512) return;
  const std::size_t needed = n * record_field::size + 64 / sizeof(double);
  if (ws.record_storage.size() != needed) ws.record_storage.assign(needed, 0.0);
}

void prepare_workspace(ForceWorkspace& ws, int parts) {
  ws.fx.resize(static_cast<std::size_t>(parts));
  ws.fy.resize(static_cast<std::size_t>(parts));
  ws.torque.resize(static_cast<std::size_t>(parts));
}

ContactSummary compute_contact_forces(const LinearSpringDashpot& law, double dt, const Box& box, Grains& g,
                                      NeighbourList& list, ForceWorkspace& ws, int threads, ContactRecord* record) {
  const std::size_t n = g.size();
  std::fill(g.fx.begin(), g.fx.end(), 0.0);
  std::fill(g.fy.begin(), g.fy.end(), 0.0);
  std::fill(g.torque.begin(), g.torque.end(), 0.0);
  if (record) {
    record->fx.assign(list.partner.size(), 0.0);
    record->fy.assign(list.partner.size(), 0.0);
  }
  const int parts = std::max(1, static_cast<int>(list.thread_rows.size()) - 1);
  if (parts == 1 || threads <= 1) {
    if (ws.kernel == ContactKernel::avx512) {
      prepare_records(ws, n);
      ensure_flat_rows(list);
      ensure_pair_masses(list, g);
      pack_records(g, 0, n, ws.records());
    }
    const RowResult r = kernel_rows(law, dt, box, g, list, ws.kernel, ws.records(), 0, static_cast<std::uint32_t>(n),
                                    g.fx.data(), g.fy.data(), g.torque.data(), record);
    return {r.max_overlap, r.contacts};
  }
  std::vector<ContactSummary> results(static_cast<std::size_t>(parts));
  prepare_workspace(ws, parts);
  prepare_records(ws, n);
  ensure_flat_rows(list);
  ensure_pair_masses(list, g);
  const TeamReady ready{false, true};  // zeroed above
#pragma omp parallel num_threads(parts)
  {
    const int me = omp_get_thread_num();
    results[static_cast<std::size_t>(me)] = team_contact_forces(law, dt, box, g, list, ws, me, record, ready);
  }
  ContactSummary s;
  for (const auto& r : results) {
    s.max_overlap = std::max(s.max_overlap, r.max_overlap);
    s.contacts += r.contacts;
  }
  return s;
}

}  // namespace gouge::dem
