#include "dem/spatial_sort.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

namespace gouge::dem {

void sort_grains_spatially(System& s, int threads, double cell) {
  Grains& g = s.grains;
  const std::size_t n_free = g.free_count;
  if (n_free < 2) return build_neighbour_list(s.list, g, s.box, threads);
  const int nx = std::max(1, static_cast<int>(std::floor(s.box.length / cell)));
  const double cell_x = s.box.length / nx;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n_free);
  for (std::size_t i = 0; i < n_free; ++i) {
    const auto cy = static_cast<std::uint64_t>(std::max(0.0, std::floor((g.y[i] - s.bottom_y) / cell)));
    const auto cx = static_cast<std::uint64_t>(std::min(nx - 1, static_cast<int>(s.box.wrap(g.x[i]) / cell_x)));
    keyed[i] = {cy * static_cast<std::uint64_t>(nx) + cx, static_cast<std::uint32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());  // (key, old index): a total order, deterministic
  std::vector<std::uint32_t> new_of_old(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) new_of_old[i] = static_cast<std::uint32_t>(i);
  for (std::size_t k = 0; k < n_free; ++k) new_of_old[keyed[k].second] = static_cast<std::uint32_t>(k);

  // Springs by pair, in the new labels.
  std::vector<std::tuple<std::uint32_t, std::uint32_t, double>> springs;
  const NeighbourList& old = s.list;
  if (old.start.size() == g.size() + 1)
    for (std::size_t i = 0; i < g.size(); ++i)
      for (std::uint32_t e = old.start[i]; e < old.start[i + 1]; ++e)
        if (old.spring[e] != 0.0) {
          const std::uint32_t a = new_of_old[i], b = new_of_old[old.partner[e]];
          springs.emplace_back(std::min(a, b), std::max(a, b), old.spring[e]);
        }

  std::vector<double> buffer(n_free);
  for (std::vector<double>* v : g.arrays()) {
    for (std::size_t k = 0; k < n_free; ++k) buffer[k] = (*v)[keyed[k].second];
    std::copy(buffer.begin(), buffer.end(), v->begin());
  }
  std::vector<std::uint32_t> ids(n_free);
  for (std::size_t k = 0; k < n_free; ++k) ids[k] = g.id[keyed[k].second];
  std::copy(ids.begin(), ids.end(), g.id.begin());

  s.list.start.clear();  // the old rows are in the old labels: no carry-over by row
  build_neighbour_list(s.list, g, s.box, threads);
  for (const auto& [a, b, lambda] : springs) {
    const auto first = s.list.partner.begin() + s.list.start[a], last = s.list.partner.begin() + s.list.start[a + 1];
    const auto at = std::lower_bound(first, last, b);
    // A pair with a spring is in contact, hence within the list's reach: always found.
    if (at != last && *at == b) s.list.spring[static_cast<std::size_t>(at - s.list.partner.begin())] = lambda;
  }
}

void rebuild_neighbours(System& s, int threads) {
  if (s.sort_every > 0 && s.list.builds % s.sort_every == s.sort_every - 1)
    sort_grains_spatially(s, threads);
  else
    build_neighbour_list(s.list, s.grains, s.box, threads);
}

}  // namespace gouge::dem
