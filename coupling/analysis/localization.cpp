#include "coupling/analysis/localization.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace gouge {

double localization_index(const std::vector<double>& v, const std::vector<double>& y, double H, double* centre) {
  // Signed: the narrowest [y_a, y_b] over which v rises by 80% of the jump across the layer, so
  // that noise (which adds |dv| everywhere) cannot widen it. Linear interpolation between slab
  // centres; O(n^2) over ~50 slabs.
  if (v.size() < 2) return 1.0;
  const double jump = 0.8 * (v.back() - v.front());
  if (!(jump > 0)) return 1.0;
  double best = H;
  double best_centre = 0.5 * H;
  for (std::size_t a = 0; a < v.size(); ++a)
    for (std::size_t b = a + 1; b < v.size(); ++b) {
      if (y[b] - y[a] >= best) break;
      if (v[b] - v[a] >= jump) {
        best = y[b] - y[a];
        best_centre = 0.5 * (y[a] + y[b]);
        break;
      }
    }
  if (centre) *centre = best_centre;
  return best / H;
}

Frames frames_between(const std::vector<double>& time, const std::vector<std::vector<double>>& velocity,
                      const std::vector<std::vector<double>>& porosity, double first_time, double last_time) {
  Frames out;
  for (std::size_t f = 0; f < time.size() && f < velocity.size() && f < porosity.size(); ++f)
    if (time[f] >= first_time && time[f] <= last_time) {
      out.velocity.push_back(velocity[f]);
      out.porosity.push_back(porosity[f]);
    }
  return out;
}

LocalizationReport analyse_localization(const std::vector<std::vector<double>>& velocity,
                                        const std::vector<std::vector<double>>& porosity, const std::vector<double>& y,
                                        double V, double H, double wall_exclusion, std::uint64_t seed) {
  LocalizationReport out;
  out.frames = velocity.size();
  if (velocity.empty() || y.size() < 3) return out;
  const std::size_t slabs = y.size();
  std::vector<double> mean(slabs, 0.0);
  for (const auto& f : velocity)
    for (std::size_t k = 0; k < slabs; ++k) mean[k] += f[k] / velocity.size();
  // Sampling noise of one slab's velocity, from the second differences of every frame
  // (var = 1.5 sigma^2 for white noise), by the median so that band edges do not count.
  std::vector<double> second;
  for (const auto& f : velocity)
    for (std::size_t k = 1; k + 1 < slabs; ++k) second.push_back(std::abs(f[k] - 0.5 * (f[k - 1] + f[k + 1])));
  std::nth_element(second.begin(), second.begin() + second.size() / 2, second.end());
  const double noise = 1.4826 * second[second.size() / 2] / std::sqrt(1.5);
  for (const auto& f : velocity) {
    double c = 0;
    out.index.push_back(localization_index(f, y, H, &c));
    out.centre.push_back(c);
  }
  // Null: 400 frames of mean + noise.
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> null;
  for (int r = 0; r < 400; ++r) {
    std::vector<double> f(slabs);
    for (std::size_t k = 0; k < slabs; ++k) f[k] = mean[k] + noise * gauss(rng);
    null.push_back(localization_index(f, y, H));
  }
  std::sort(null.begin(), null.end());
  out.null_threshold = null[null.size() / 20];
  std::vector<double> centres;
  for (std::size_t k = 0; k < out.index.size(); ++k)
    if (out.index[k] < std::min(out.null_threshold, banded_index)) centres.push_back(out.centre[k]);
  out.banded_fraction = static_cast<double>(centres.size()) / static_cast<double>(out.index.size());
  if (centres.size() > 1) {
    double m = 0, s = 0;
    for (double c : centres) m += c / centres.size();
    for (double c : centres) s += (c - m) * (c - m) / (centres.size() - 1);
    out.centre_spread = std::sqrt(s);
  }
  // Porosity inside / outside fast zones, slabs farther than wall_exclusion from the walls.
  double in = 0, out_sum = 0;
  std::size_t n_in = 0, n_out = 0;
  const double mean_rate = V / H;
  for (std::size_t f = 0; f < velocity.size() && f < porosity.size(); ++f)
    for (std::size_t k = 1; k + 1 < slabs; ++k) {
      if (y[k] < wall_exclusion || y[k] > H - wall_exclusion) continue;
      const double rate = (velocity[f][k + 1] - velocity[f][k - 1]) / (y[k + 1] - y[k - 1]);
      if (rate > mean_rate)
        in += porosity[f][k], ++n_in;
      else
        out_sum += porosity[f][k], ++n_out;
    }
  out.porosity_inside = n_in ? in / n_in : 0.0;
  out.porosity_outside = n_out ? out_sum / n_out : 0.0;
  return out;
}

}  // namespace gouge
