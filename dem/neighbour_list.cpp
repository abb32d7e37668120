#include "dem/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "dem/contact_law.hpp"

namespace gouge::dem {

bool needs_rebuild(const NeighbourList& list, const Grains& grains, const Box& box) {
  const std::size_t n = grains.size();
  if (list.x_ref.size() != n) return true;
  const double limit_sq = 0.25 * list.skin * list.skin;
  const int threads = std::max(1, static_cast<int>(list.thread_rows.size()) - 1);
  double worst = 0.0;
#pragma omp parallel num_threads(threads) reduction(max : worst) if (threads > 1 && n > 4000)
  {
    const auto parts = static_cast<std::size_t>(omp_get_num_threads()),
               me = static_cast<std::size_t>(omp_get_thread_num());
    worst = largest_move_sq(list, grains, box, n * me / parts, n * (me + 1) / parts);
  }
  return worst > limit_sq;
}

namespace {
void compute_thread_reach(NeighbourList& list) {
  const std::size_t parts = list.thread_rows.empty() ? 0 : list.thread_rows.size() - 1;
  list.thread_reach.assign(parts, 0);
  for (std::size_t p = 0; p < parts; ++p) {
    std::uint32_t reach = list.thread_rows[p + 1];
    if (list.start.empty()) {  // no list yet
      list.thread_reach[p] = reach;
      continue;
    }
    for (std::uint32_t k = list.start[list.thread_rows[p]]; k < list.start[list.thread_rows[p + 1]]; ++k)
      reach = std::max(reach, list.partner[k] + 1);
    list.thread_reach[p] = reach;
  }
}
}  // namespace

void ensure_flat_rows(NeighbourList& list) {
  if (list.thread_reach.size() + 1 != list.thread_rows.size()) compute_thread_reach(list);
  if (list.row.size() == list.partner.size()) return;
  list.row.resize(list.partner.size());
  for (std::uint32_t i = 0; i + 1 < list.start.size(); ++i)
    std::fill(list.row.begin() + list.start[i], list.row.begin() + list.start[i + 1], i);
}

namespace {
/// Each entry k in [first, last) its pair's effective mass, from the flat rows.
void fill_pair_masses(double* mass, const std::uint32_t* row, const std::uint32_t* partner, const Grains& g,
                      std::size_t first, std::size_t last) {
  const double* icm = g.inv_contact_mass.data();
  for (std::size_t k = first; k < last; ++k) mass[k] = effective_mass(icm[row[k]], icm[partner[k]]);
}
}  // namespace

void ensure_pair_masses(NeighbourList& list, const Grains& g) {
  if (list.pair_mass.size() == list.partner.size() && list.pair_mass_build == list.builds) return;
  list.pair_mass.resize(list.partner.size());
  fill_pair_masses(list.pair_mass.data(), list.row.data(), list.partner.data(), g, 0, list.partner.size());
  list.pair_mass_build = list.builds;
}

namespace {
bool both_walls(const Grains& g, std::size_t i, std::size_t j) { return g.is_wall(i) && g.is_wall(j); }

bool within(const Grains& g, const Box& box, std::size_t i, std::size_t j, double skin) {
  const double dx = box.min_image(g.x[j] - g.x[i]);
  const double dy = g.y[j] - g.y[i];
  const double reach = g.radius[i] + g.radius[j] + skin;
  return dx * dx + dy * dy < reach * reach;
}
}  // namespace

namespace {

/// Grains binned into square-ish cells at least one list reach wide (periodic in x).
struct CellGrid {
  int nx = 1, ny = 1;
  std::vector<std::uint32_t> cell_of, cell_start, order;
  /// The distinct cells in x around column cx (fewer than 3 when the grid is that narrow).
  int columns_around(int cx, int out[3]) const {
    if (nx == 1) return out[0] = 0, 1;
    if (nx == 2) return out[0] = 0, out[1] = 1, 2;
    out[0] = (cx + nx - 1) % nx, out[1] = cx, out[2] = (cx + 1) % nx;
    return 3;
  }
};

CellGrid bin_grains(const Grains& g, const Box& box, double skin) {
  const std::size_t n = g.size();
  const double max_radius = *std::max_element(g.radius.begin(), g.radius.end());
  const double reach = 2.0 * max_radius + skin;
  const double y_min = *std::min_element(g.y.begin(), g.y.end());
  const double y_max = *std::max_element(g.y.begin(), g.y.end());
  CellGrid grid;
  grid.nx = std::max(1, static_cast<int>(std::floor(box.length / reach)));
  grid.ny = std::max(1, static_cast<int>(std::floor((y_max - y_min) / reach)) + 1);
  const double cell_x = box.length / grid.nx;
  // Counting sort of grains into cells.
  grid.cell_of.resize(n);
  grid.cell_start.assign(static_cast<std::size_t>(grid.nx) * grid.ny + 1, 0);
  grid.order.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = std::min(static_cast<int>(box.wrap(g.x[i]) / cell_x), grid.nx - 1);
    const int cy = std::min(static_cast<int>((g.y[i] - y_min) / reach), grid.ny - 1);
    grid.cell_of[i] = static_cast<std::uint32_t>(cy * grid.nx + cx);
    ++grid.cell_start[grid.cell_of[i] + 1];
  }
  for (std::size_t c = 1; c < grid.cell_start.size(); ++c) grid.cell_start[c] += grid.cell_start[c - 1];
  std::vector<std::uint32_t> fill(grid.cell_start.begin(), grid.cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) grid.order[fill[grid.cell_of[i]]++] = static_cast<std::uint32_t>(i);
  return grid;
}

/// Rows [lo, hi): every j > i within reach in the 3 x 3 cells around i, each row sorted by j;
/// the partners go to `partners` row after row, each row's length to count[i]. Wall grains have
/// empty rows (every j > i of a wall grain is a wall grain).
void find_rows(const CellGrid& grid, const Grains& g, const Box& box, double skin, std::size_t lo, std::size_t hi,
               std::vector<std::uint32_t>& partners, std::uint32_t* count) {
  partners.clear();
  for (std::size_t i = lo; i < hi; ++i) {
    const std::size_t first = partners.size();
    if (!g.is_wall(i)) {
      const int cx = static_cast<int>(grid.cell_of[i] % static_cast<std::uint32_t>(grid.nx));
      const int cy = static_cast<int>(grid.cell_of[i] / static_cast<std::uint32_t>(grid.nx));
      int columns[3];
      const int nc = grid.columns_around(cx, columns);
      for (int ky = std::max(0, cy - 1); ky <= std::min(grid.ny - 1, cy + 1); ++ky)
        for (int c = 0; c < nc; ++c) {
          const std::size_t k =
              static_cast<std::size_t>(ky) * static_cast<std::size_t>(grid.nx) + static_cast<std::size_t>(columns[c]);
          for (std::uint32_t a = grid.cell_start[k]; a < grid.cell_start[k + 1]; ++a) {
            const std::uint32_t j = grid.order[a];
            if (j > i && within(g, box, i, j, skin)) partners.push_back(j);
          }
        }
      std::sort(partners.begin() + static_cast<std::ptrdiff_t>(first), partners.end());
    }
    count[i] = static_cast<std::uint32_t>(partners.size() - first);
  }
}

/// Rows [lo, hi) of the new list take the springs of the same pairs in the old one (both
/// sorted by partner).
void carry_springs(const NeighbourList& old, std::vector<double>& spring, const std::vector<std::uint32_t>& start,
                   const std::vector<std::uint32_t>& partner, std::size_t lo, std::size_t hi) {
  for (std::size_t i = lo; i < hi; ++i) {
    std::uint32_t o = old.start[i];
    const std::uint32_t old_end = old.start[i + 1];
    for (std::uint32_t k = start[i]; k < start[i + 1] && o < old_end; ++k) {
      while (o < old_end && old.partner[o] < partner[k]) ++o;
      if (o < old_end && old.partner[o] == partner[k]) spring[k] = old.spring[o];
    }
  }
}

/// Below this many grains a rebuild runs on one thread (the team's start costs more).
constexpr std::size_t parallel_build_grains = 3000;

}  // namespace

void build_neighbour_list(NeighbourList& list, const Grains& g, const Box& box, int threads) {
  const std::size_t n = g.size();
  const CellGrid grid = bin_grains(g, box, list.skin);
  const int parts = threads > 1 && n >= parallel_build_grains ? threads : 1;
  std::vector<std::vector<std::uint32_t>> found(static_cast<std::size_t>(parts));
  std::vector<std::uint32_t> start(n + 1, 0), partner, row;
  std::vector<double> spring, mass = std::move(list.pair_mass);
  const bool carry = list.start.size() == n + 1;
  // Rows are found by every member for its share of the grains, then laid end to end: the
  // list is the same for any number of members.
#pragma omp parallel num_threads(parts) if (parts > 1)
  {
    const auto me = static_cast<std::size_t>(omp_get_thread_num());
    const auto m = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t lo = n * me / m, hi = n * (me + 1) / m;
    find_rows(grid, g, box, list.skin, lo, hi, found[me], start.data() + 1);
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t i = 1; i <= n; ++i) start[i] += start[i - 1];
      partner.resize(start[n]);
      row.resize(start[n]);
      spring.assign(start[n], 0.0);
      mass.resize(start[n]);
    }
    std::copy(found[me].begin(), found[me].end(), partner.begin() + start[lo]);
    for (std::size_t i = lo; i < hi; ++i)
      std::fill(row.begin() + start[i], row.begin() + start[i + 1], static_cast<std::uint32_t>(i));
    fill_pair_masses(mass.data(), row.data(), partner.data(), g, start[lo], start[hi]);
    if (carry) carry_springs(list, spring, start, partner, lo, hi);
  }
  list.start = std::move(start);
  list.partner = std::move(partner);
  list.row = std::move(row);
  list.spring = std::move(spring);
  list.x_ref = g.x;
  list.y_ref = g.y;
  list.pair_mass = std::move(mass);  // by fill_pair_masses, as ensure_pair_masses
  list.pair_mass_build = ++list.builds;

  balance_rows(list, threads);
}

void balance_rows(NeighbourList& list, int threads) {
  // Balance the estimated cost of the rows over threads (row_cost), members after the first
  // also paying buffer_sum_cost a listed row. Which contacts touch is read from the springs (a
  // touching pair carries one), so the split is a function of the state.
  const std::size_t n = list.start.empty() ? 0 : list.start.size() - 1;
  const int parts = std::max(1, threads);
  list.thread_rows.assign(static_cast<std::size_t>(parts) + 1, 0);
  // Costs of rows [0, i): to the first member (cost_before) and to the others (paid_before).
  std::vector<double> cost_before(n + 1, 0.0), paid_before(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t touching = 0;
    for (std::uint32_t k = list.start[i]; k < list.start[i + 1]; ++k) touching += list.spring[k] != 0.0;
    const std::size_t entries = list.start[i + 1] - list.start[i];
    const double cost = row_cost(entries, touching);
    cost_before[i + 1] = cost_before[i] + cost;
    paid_before[i + 1] = paid_before[i] + cost + (entries > 0 ? buffer_sum_cost : 0.0);
  }
  // Each member before the last takes rows until its cost reaches `share`; `share` is bisected
  // until the last member's remainder matches it. Returns that remainder.
  auto split = [&](double share) {
    std::size_t row = 0;
    for (int p = 1; p < parts; ++p) {
      const std::vector<double>& before = p == 1 ? cost_before : paid_before;  // member p - 1's
      const double goal = before[row] + share;
      const auto first = before.begin() + static_cast<std::ptrdiff_t>(row);
      const auto end = before.begin() + static_cast<std::ptrdiff_t>(n);  // at most every row
      row = static_cast<std::size_t>(std::lower_bound(first, end, goal) - before.begin());
      list.thread_rows[static_cast<std::size_t>(p)] = static_cast<std::uint32_t>(row);
    }
    const std::size_t last = list.thread_rows[static_cast<std::size_t>(parts) - 1];
    return paid_before[n] - paid_before[last];
  };
  // The costliest member of the split at `share` (rows [thread_rows[p], thread_rows[p + 1])).
  auto costliest = [&](double share) {
    split(share);
    list.thread_rows[static_cast<std::size_t>(parts)] = static_cast<std::uint32_t>(n);
    double most = 0.0;
    for (int p = 0; p < parts; ++p) {
      const std::size_t a = list.thread_rows[static_cast<std::size_t>(p)],
                        b = list.thread_rows[static_cast<std::size_t>(p) + 1];
      most = std::max(most, p == 0 ? cost_before[b] - cost_before[a] : paid_before[b] - paid_before[a]);
    }
    return most;
  };
  if (parts > 1) {
    double low = 0.0, high = cost_before[n];
    for (int iteration = 0; iteration < 60 && high - low > 1e-9 * (1.0 + cost_before[n]); ++iteration) {
      const double share = 0.5 * (low + high);
      (split(share) > share ? low : high) = share;
    }
    // Either side of the last row to move: the one whose costliest member costs less.
    if (costliest(low) > costliest(high))
      split(high);
    else
      split(low);
  }
  list.thread_rows[static_cast<std::size_t>(parts)] = static_cast<std::uint32_t>(n);
  compute_thread_reach(list);
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Grains& g, const Box& box, double skin) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < g.size(); ++i)
    for (std::uint32_t j = i + 1; j < g.size(); ++j)
      if (!both_walls(g, i, j) && within(g, box, i, j, skin)) pairs.emplace_back(i, j);
  return pairs;
}

}  // namespace gouge::dem
