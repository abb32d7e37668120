#include "dem/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <utility>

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
bool both_walls(const Grains& g, std::size_t i, std::size_t j) { return g.is_wall(i) && g.is_wall(j); }

bool within(const Grains& g, const Box& box, std::size_t i, std::size_t j, double skin) {
  const double dx = box.min_image(g.x[j] - g.x[i]);
  const double dy = g.y[j] - g.y[i];
  const double reach = g.radius[i] + g.radius[j] + skin;
  return dx * dx + dy * dy < reach * reach;
}
}  // namespace

void build_neighbour_list(NeighbourList& list, const Grains& g, const Box& box, int threads) {
  const std::size_t n = g.size();
  const double max_radius = *std::max_element(g.radius.begin(), g.radius.end());
  const double reach = 2.0 * max_radius + list.skin;
  const double y_min = *std::min_element(g.y.begin(), g.y.end());
  const double y_max = *std::max_element(g.y.begin(), g.y.end());
  const int nx = std::max(1, static_cast<int>(std::floor(box.length / reach)));
  const int ny = std::max(1, static_cast<int>(std::floor((y_max - y_min) / reach)) + 1);
  const double cell_x = box.length / nx;

  // Counting sort of grains into cells.
  std::vector<std::uint32_t> cell_of(n), cell_start(static_cast<std::size_t>(nx) * ny + 1, 0), order(n);
  for (std::size_t i = 0; i < n; ++i) {
    int cx = static_cast<int>(box.wrap(g.x[i]) / cell_x);
    cx = std::min(cx, nx - 1);
    int cy = std::min(static_cast<int>((g.y[i] - y_min) / reach), ny - 1);
    cell_of[i] = static_cast<std::uint32_t>(cy * nx + cx);
    ++cell_start[cell_of[i] + 1];
  }
  for (std::size_t c = 1; c < cell_start.size(); ++c) cell_start[c] += cell_start[c - 1];
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }

  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  pairs.reserve(n * 3);
  auto consider = [&](std::uint32_t i, std::uint32_t j) {
    if (both_walls(g, i, j) || !within(g, box, i, j, list.skin)) return;
    pairs.emplace_back(std::min(i, j), std::max(i, j));
  };
  // Half stencil: own cell (i < j), then E, NE, N, NW. With fewer than 3 cells in x the
  // periodic neighbours coincide, so fall back to the full row of cells once.
  const int offsets[4][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};
  for (int cy = 0; cy < ny; ++cy) {
    for (int cx = 0; cx < nx; ++cx) {
      const std::uint32_t c = static_cast<std::uint32_t>(cy * nx + cx);
      for (std::uint32_t a = cell_start[c]; a < cell_start[c + 1]; ++a)
        for (std::uint32_t b = a + 1; b < cell_start[c + 1]; ++b) consider(order[a], order[b]);
      if (nx < 3) {
        // All distinct cells of the next row(s) and the other cells of this row, once each.
        for (int ox = 0; ox < nx; ++ox) {
          for (int oy = 0; oy <= 1; ++oy) {
            if (oy == 0 && ox <= cx) continue;
            const int ky = cy + oy;
            if (ky >= ny) continue;
            const std::uint32_t k = static_cast<std::uint32_t>(ky * nx + ox);
            for (std::uint32_t a = cell_start[c]; a < cell_start[c + 1]; ++a)
              for (std::uint32_t b = cell_start[k]; b < cell_start[k + 1]; ++b) consider(order[a], order[b]);
          }
        }
        continue;
      }
      for (const auto& o : offsets) {
        const int ky = cy + o[1];
        if (ky >= ny) continue;
        const int kx = (cx + o[0] + nx) % nx;
        const std::uint32_t k = static_cast<std::uint32_t>(ky * nx + kx);
        for (std::uint32_t a = cell_start[c]; a < cell_start[c + 1]; ++a)
          for (std::uint32_t b = cell_start[k]; b < cell_start[k + 1]; ++b) consider(order[a], order[b]);
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());

  std::vector<std::uint32_t> start(n + 1, 0), partner(pairs.size());
  std::vector<double> spring(pairs.size(), 0.0);
  for (const auto& p : pairs) ++start[p.first + 1];
  for (std::size_t i = 1; i <= n; ++i) start[i] += start[i - 1];
  for (std::size_t k = 0; k < pairs.size(); ++k) partner[k] = pairs[k].second;
  // Carry the springs over: both old and new rows are sorted by partner.
  if (list.start.size() == n + 1) {
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t old = list.start[i];
      const std::uint32_t old_end = list.start[i + 1];
      for (std::uint32_t k = start[i]; k < start[i + 1] && old < old_end; ++k) {
        while (old < old_end && list.partner[old] < partner[k]) ++old;
        if (old < old_end && list.partner[old] == partner[k]) spring[k] = list.spring[old];
      }
    }
  }
  list.start = std::move(start);
  list.partner = std::move(partner);
  list.spring = std::move(spring);
  list.x_ref = g.x;
  list.y_ref = g.y;
  ++list.builds;

  balance_rows(list, threads);
}

void balance_rows(NeighbourList& list, int threads) {
  // Balance entries (plus a per-row cost) over threads.
  const std::size_t n = list.start.empty() ? 0 : list.start.size() - 1;
  const int parts = std::max(1, threads);
  list.thread_rows.assign(static_cast<std::size_t>(parts) + 1, 0);
  const double total = n ? static_cast<double>(list.start[n]) + 0.5 * static_cast<double>(n) : 0.0;
  std::size_t row = 0;
  for (int p = 1; p < parts; ++p) {
    const double target = total * p / parts;
    while (row < n && list.start[row] + 0.5 * static_cast<double>(row) < target) ++row;
    list.thread_rows[static_cast<std::size_t>(p)] = static_cast<std::uint32_t>(row);
  }
  list.thread_rows[static_cast<std::size_t>(parts)] = static_cast<std::uint32_t>(n);
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Grains& g, const Box& box, double skin) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < g.size(); ++i)
    for (std::uint32_t j = i + 1; j < g.size(); ++j)
      if (!both_walls(g, i, j) && within(g, box, i, j, skin)) pairs.emplace_back(i, j);
  return pairs;
}

}  // namespace gouge::dem
