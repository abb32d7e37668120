#include "coupling/runs/continuum_sweep.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <optional>
#include <stdexcept>
#include <thread>

#include "coupling/runs/continuum_run.hpp"

namespace gouge {

namespace {

/// body(i) for i < n on `threads` threads (the caller's among them), indices handed out in turn.
template <class Body>
void parallel_over(std::size_t n, int threads, const Body& body) {
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next++) < n;) body(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

}  // namespace

ContinuumSweep sweep_continuum(const SceneTemplate& base, const std::vector<SweepAxis>& axes,
                               std::optional<continuum::ModelKind> model, int threads,
                               const std::vector<std::string>& common, const std::function<void(Scene&)>& adjust) {
  ContinuumSweep out;
  std::size_t points = 1;
  for (const auto& axis : axes) {
    if (axis.values.empty()) throw std::invalid_argument("sweep: the axis " + axis.key + " has no values");
    out.shape.push_back(axis.values.size());
    points *= axis.values.size();
  }
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<std::size_t>(threads, std::max<std::size_t>(points, 1)));
  // Every point's scene is built and validated first (on the sweep's threads): a bad value is
  // refused, naming its key, before any solve runs; with several bad points, the first's.
  // Built in place on the workers: default-made scenes would be allocated by this thread and
  // freed by the workers (malloc's arenas then contend; 1.2x less scaling on two threads).
  std::vector<std::optional<Scene>> scenes(points);
  std::vector<std::exception_ptr> refused(points);
  parallel_over(points, threads, [&](std::size_t i) {
    try {
      std::vector<std::string> sets = common;
      std::size_t rest = i;
      for (std::size_t a = axes.size(); a-- > 0;) {
        sets.push_back(axes[a].key + "=" + axes[a].values[rest % axes[a].values.size()]);
        rest /= axes[a].values.size();
      }
      scenes[i].emplace(base.with(sets));
      if (adjust) adjust(*scenes[i]);
    } catch (...) {
      refused[i] = std::current_exception();
    }
  });
  for (const auto& e : refused)
    if (e) std::rethrow_exception(e);
  for (auto* v : {&out.friction, &out.inertial_number, &out.wall_velocity, &out.porosity, &out.thickness,
                  &out.band_fraction, &out.cpu_seconds})
    v->assign(points, 0.0);
  out.state.assign(points, "");
  out.model.assign(points, "");
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  parallel_over(points, threads, [&](std::size_t i) {
    if (failed) return;
    try {
      const ContinuumRun r = run_continuum(*scenes[i], model, false);
      out.friction[i] = r.profile.friction;
      out.inertial_number[i] = r.profile.inertial_number;
      out.wall_velocity[i] = r.profile.wall_velocity;
      out.porosity[i] = r.porosity;
      out.thickness[i] = r.profile.thickness;
      out.band_fraction[i] = r.band_fraction;
      out.cpu_seconds[i] = r.cpu_seconds;
      out.state[i] = r.state;
      out.model[i] = continuum::to_string(r.model);
    } catch (...) {
      if (!failed.exchange(true)) error = std::current_exception();
    }
  });
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace gouge
