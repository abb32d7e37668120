#include "coupling/cli/sweep_mpi.hpp"

#include <fcntl.h>
#include <mpi.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "coupling/cli/dem_command.hpp"
#include "coupling/cli/sweep_plan.hpp"
#include "coupling/io/checkpoint.hpp"

namespace gouge {

namespace {

constexpr int token_length = 32;

/// Finalizes MPI on every exit path of the campaign.
struct MpiSession {
  MpiSession() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank = 0;
  int size = 1;
};

/// A token unique to this launch, made on rank 0 and shared with every rank.
std::string launch_token(const MpiSession& mpi) {
  char token[token_length] = {};
  if (mpi.rank == 0) {
    const auto now = std::chrono::system_clock::now().time_since_epoch().count();
    std::snprintf(token, sizeof token, "%llx-%x", static_cast<unsigned long long>(now),
                  static_cast<unsigned>(getpid()));
  }
  MPI_Bcast(token, token_length, MPI_CHAR, 0, MPI_COMM_WORLD);
  return std::string(token);
}

std::filesystem::path claim_path(const SweepPlan& plan, std::size_t i, const std::string& token) {
  return plan.output / (scene_name(i) + "." + token + ".claim");
}

/// True when this rank now owns scene i for this launch.
bool claim(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0644);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

/// Removes the claims of finished scenes (any launch's) and of this launch.
void remove_claims(const SweepPlan& plan, const std::string& token) {
  for (const auto& entry : std::filesystem::directory_iterator(plan.output)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".claim") continue;
    const std::string scene = name.substr(0, name.find('.'));
    const bool done = std::filesystem::exists(plan.output / (scene + ".done"));
    if (done || name.find("." + token + ".") != std::string::npos) std::filesystem::remove(entry.path());
  }
}

}  // namespace

int run_dem_sweep_mpi(const SweepOptions& o) {
  const SweepPlan plan = read_sweep_plan(o.path);
  if (plan.engine != "dem")
    throw std::invalid_argument("--mpi: engine = \"" + plan.engine +
                                "\": allowed dem (continuum sweeps run in-process, without MPI; a lammps sweep runs "
                                "without --mpi, each scene's LAMMPS on `ranks` MPI ranks)");
  MpiSession mpi;
  const std::string token = launch_token(mpi);
  int failures = 0, ran = 0;
  // Ranks start at different scenes so that their first claims do not collide.
  const std::size_t n = plan.rows.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (k + static_cast<std::size_t>(mpi.rank)) % n;
    if (std::filesystem::exists(scene_done_marker(plan, i))) continue;
    if (!claim(claim_path(plan, i, token))) continue;
    if (!o.quiet) std::fprintf(stderr, "sweep: rank %d of %d started %s\n", mpi.rank, mpi.size, scene_name(i).c_str());
    DemOptions dem;
    dem.scene_path = plan.scene_path;
    dem.output = scene_result(plan, i).string();
    dem.overrides = plan.sets[i];
    dem.resume = true;
    dem.quiet = true;
    int status = 1;
    try {
      status = run_dem(dem);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "sweep: %s: %s\n", scene_name(i).c_str(), e.what());
    }
    ++ran;
    if (status == 0) {
      std::ofstream(scene_done_marker(plan, i)) << "ok\n";
    } else {
      ++failures;
      std::fprintf(stderr, "sweep: %s failed on rank %d; rerun the sweep to resume it\n", scene_name(i).c_str(),
                   mpi.rank);
    }
  }
  int total_failures = 0;
  MPI_Allreduce(&failures, &total_failures, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  int exit_status = 0;
  if (mpi.rank == 0) {
    remove_claims(plan, token);
    io::write_file_atomically((plan.output / "table.csv").string(), dem_table(plan));
    exit_status = report_dem_sweep(plan, total_failures);
    std::fflush(stdout);
  }
  MPI_Bcast(&exit_status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!o.quiet) std::fprintf(stderr, "sweep: rank %d ran %d scenes\n", mpi.rank, ran);
  return exit_status;
}

}  // namespace gouge
