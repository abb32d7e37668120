#include "coupling/cli/sweep_command.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "coupling/cli/stop_signals.hpp"
#include "coupling/cli/sweep_mpi.hpp"
#include "coupling/cli/sweep_plan.hpp"
#include "coupling/io/checkpoint.hpp"
#include "coupling/io/scene_file.hpp"
#include "coupling/runs/continuum_run.hpp"

namespace gouge {

namespace {

std::optional<continuum::ModelKind> model_kind(const std::optional<std::string>& name) {
  if (!name) return std::nullopt;
  return continuum::model_kind_named(*name);
}

int run_continuum_sweep(const SweepPlan& plan) {
  const auto kind = model_kind(plan.model);
  std::ostringstream table;
  table << table_header(plan);
  for (std::size_t i = 0; i < plan.rows.size(); ++i) {
    const Scene scene = load_scene(plan.scene_path, plan.sets[i]);
    const ContinuumRun r = run_continuum(scene, kind, false);
    table << scene_name(i);
    for (const auto& v : plan.rows[i]) table << "," << v;
    table << "," << r.state << "," << r.profile.inertial_number << "," << r.profile.friction << "," << r.porosity << ","
          << r.profile.wall_velocity << "," << r.profile.thickness << "," << r.cpu_seconds << "\n";
  }
  io::write_file_atomically((plan.output / "table.csv").string(), table.str());
  std::printf("sweep %s: %zu scenes (continuum) -> %s\n", plan.path.c_str(), plan.rows.size(),
              (plan.output / "table.csv").c_str());
  return 0;
}

/// A pool of `gouge dem --resume` worker processes; scenes with a .done marker are skipped.
int run_dem_sweep_local(const SweepPlan& plan, const SweepOptions& o) {
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < plan.rows.size(); ++i)
    if (!std::filesystem::exists(scene_done_marker(plan, i))) pending.push_back(i);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  int failures = 0, stopped = 0;
  // SIGTERM / SIGINT: no new scene starts, the running ones are asked to stop (they checkpoint
  // and exit 3), and the sweep exits 3 once they have; rerunning it resumes them.
  const StopSignals signals;
  bool forwarded = false;
  while (next < pending.size() || !running.empty()) {
    if (StopSignals::requested() && !forwarded) {
      next = pending.size();
      for (const auto& [pid, scene] : running) kill(pid, StopSignals::signal_number());
      forwarded = true;
    }
    while (next < pending.size() && static_cast<long>(running.size()) < plan.processes) {
      const std::size_t i = pending[next++];
      std::vector<std::string> args{o.self, "dem", plan.scene_path, "-o", scene_result(plan, i).string(), "--quiet"};
      // gouge's engine resumes from its checkpoint; a LAMMPS scene not marked done is rerun.
      if (plan.engine == "lammps")
        args.insert(args.end(), {"--engine", "lammps", "--ranks", std::to_string(plan.ranks)});
      else
        args.push_back("--resume");
      for (const auto& s : plan.sets[i]) args.insert(args.end(), {"--set", s});
      const pid_t pid = fork();
      if (pid == 0) {
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        execv(o.self.c_str(), argv.data());
        _exit(127);
      }
      if (pid < 0) throw std::runtime_error("sweep: fork failed");
      running[pid] = i;
      if (!o.quiet)
        std::fprintf(stderr, "sweep: started %s (%zu of %zu)\n", scene_name(i).c_str(), next, pending.size());
    }
    int status = 0;
    const pid_t done = wait(&status);
    if (done < 0 && errno == EINTR) continue;  // a stop signal: forwarded above
    if (done < 0) break;
    const std::size_t i = running[done];
    running.erase(done);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      std::ofstream(scene_done_marker(plan, i)) << "ok\n";
    } else if (WIFEXITED(status) && WEXITSTATUS(status) == stopped_exit_status) {
      ++stopped;
    } else {
      ++failures;
      std::fprintf(stderr, "sweep: %s failed (status %d); rerun the sweep to resume it\n", scene_name(i).c_str(),
                   status);
    }
  }
  io::write_file_atomically((plan.output / "table.csv").string(), dem_table(plan));
  if (StopSignals::requested()) {
    std::fprintf(stderr, "sweep: stopped by %s: %d running scene(s) checkpointed; rerun the sweep to resume\n",
                 StopSignals::signal_name(), stopped);
    return failures ? 1 : stopped_exit_status;
  }
  return report_dem_sweep(plan, failures);
}

}  // namespace

int report_dem_sweep(const SweepPlan& plan, int failures) {
  if (failures) {
    std::printf("sweep %s: %zu scenes, %d failed\n", plan.path.c_str(), plan.rows.size(), failures);
    return 1;
  }
  std::printf("sweep %s: %zu scenes (%s) -> %s\n", plan.path.c_str(), plan.rows.size(), plan.engine.c_str(),
              (plan.output / "table.csv").c_str());
  return 0;
}

int run_sweep(const SweepOptions& o) {
  if (o.mpi) return run_dem_sweep_mpi(o);
  const SweepPlan plan = read_sweep_plan(o.path);
  if (plan.engine == "continuum") return run_continuum_sweep(plan);
  return run_dem_sweep_local(plan, o);
}

}  // namespace gouge
