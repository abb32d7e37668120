#include "coupling/runs/lammps_run.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "coupling/io/lammps_deck.hpp"
#include "coupling/io/lammps_output.hpp"

namespace gouge {

namespace {

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : std::string(fallback);
}

double children_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// Sets the run's state from one grains frame and its walls row.
void adopt_frame(dem::System& s, const io::DumpFrame& grains, const std::vector<double>& walls, double x0,
                 double external_fx, double external_fy) {
  dem::Grains& g = s.grains;
  const std::size_t id = grains.column("id"), cx = grains.column("x"), cy = grains.column("y"),
                    cvx = grains.column("vx"), cvy = grains.column("vy"), cw = grains.column("omegaz");
  if (grains.rows != g.size())
    throw std::runtime_error("LAMMPS grains frame at step " + std::to_string(grains.step) + " holds " +
                             std::to_string(grains.rows) + " atoms, the run " + std::to_string(g.size()));
  for (std::size_t r = 0; r < grains.rows; ++r) {
    const double atom = grains.at(r, id);
    if (!(atom >= 1.0 && atom <= static_cast<double>(g.size())))
      throw std::runtime_error("LAMMPS grains frame: atom id " + std::to_string(atom) + " out of range");
    const auto i = static_cast<std::size_t>(atom) - 1;
    g.x[i] = s.box.wrap(grains.at(r, cx));
    g.y[i] = grains.at(r, cy);
    g.vx[i] = grains.at(r, cvx);
    g.vy[i] = grains.at(r, cvy);
    g.omega[i] = g.is_wall(i) ? 0.0 : grains.at(r, cw);
  }
  s.top.displacement_x = walls[1] - x0;
  s.top.y = walls[2];
  s.top.vx = walls[3];
  s.top.vy = walls[4];
  // The summed force on the top wall's atoms holds the contacts and the applied load.
  s.top.contact_fx = walls[5] - external_fx;
  s.top.contact_fy = walls[6] - external_fy;
}

/// The contact list and record of one contacts frame: pairs under the lower index, each with
/// the force on that grain (normal + tangential parts as LAMMPS gives them on the first atom).
void adopt_contacts(dem::System& s, const io::DumpFrame& contacts, dem::ContactRecord& record) {
  const std::size_t n = s.grains.size();
  std::vector<std::tuple<std::uint32_t, std::uint32_t, double, double>> entries;
  entries.reserve(contacts.rows);
  for (std::size_t r = 0; r < contacts.rows; ++r) {
    const double a = contacts.at(r, 0), b = contacts.at(r, 1);
    if (!(a >= 1.0 && a <= static_cast<double>(n) && b >= 1.0 && b <= static_cast<double>(n)))
      throw std::runtime_error("LAMMPS contacts frame at step " + std::to_string(contacts.step) +
                               ": atom id out of range");
    auto i = static_cast<std::uint32_t>(a) - 1, j = static_cast<std::uint32_t>(b) - 1;
    double fx = contacts.at(r, 2) + contacts.at(r, 4), fy = contacts.at(r, 3) + contacts.at(r, 5);
    if (i > j) std::swap(i, j), fx = -fx, fy = -fy;
    entries.emplace_back(i, j, fx, fy);
  }
  std::sort(entries.begin(), entries.end());
  dem::NeighbourList& list = s.list;
  list.start.assign(n + 1, 0);
  list.partner.resize(entries.size());
  list.spring.assign(entries.size(), 0.0);
  record.fx.resize(entries.size());
  record.fy.resize(entries.size());
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const auto& [i, j, fx, fy] = entries[e];
    ++list.start[i + 1];
    list.partner[e] = j;
    record.fx[e] = fx;
    record.fy[e] = fy;
  }
  for (std::size_t i = 0; i < n; ++i) list.start[i + 1] += list.start[i];
}

/// Removes the frame dumps in `dir` (and walls.txt too with `all`).
void remove_outputs(const std::filesystem::path& dir, bool all) {
  std::vector<std::filesystem::path> doomed;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const bool dump = name.size() > 5 && name.compare(name.size() - 5, 5, ".dump") == 0;
    if (dump || (all && name == io::LammpsFiles::walls)) doomed.push_back(entry.path());
  }
  for (const auto& p : doomed) std::filesystem::remove(p);
}

}  // namespace

std::string lammps_binary() { return env_or("GOUGE_LAMMPS", "lmp"); }

bool lammps_available() {
  const std::string probe = "command -v '" + lammps_binary() + "' > /dev/null 2>&1";
  return std::system(probe.c_str()) == 0;
}

LammpsConverter::LammpsConverter(dem::ShearRun& run, std::string folder, dem::RunObserver& observer, bool keep_dumps)
    : run_(run),
      folder_(std::move(folder)),
      observer_(observer),
      keep_dumps_(keep_dumps),
      walls_file_((std::filesystem::path(folder_) / io::LammpsFiles::walls).string()) {
  const dem::System& s = run.system;
  x0_ = io::top_wall_centre_x(s);
  external_fx_ = s.loading.mode == dem::LoadingMode::stress ? s.loading.shear_stress * s.box.length : 0.0;
  external_fy_ = -s.loading.normal_stress * s.box.length;
  next_step_ = s.step + run.sample_interval;
}

void LammpsConverter::read_walls() {
  for (auto& values : walls_file_.new_rows()) {
    if (values.size() != 7)
      throw std::runtime_error(folder_ + "/" + io::LammpsFiles::walls +
                               ": expected rows of 7 numbers (step, top x, y, vx, vy, fx, fy), found " +
                               std::to_string(values.size()));
    const auto step = static_cast<std::uint64_t>(std::llround(values[0]));
    walls_[step] = std::move(values);
  }
}

bool LammpsConverter::convert_ready(bool finished) {
  dem::System& s = run_.system;
  const std::uint64_t every = run_.sample_interval;
  read_walls();
  io::DumpFrame grains_frame, contacts_frame;
  while (run_.state == dem::RunState::running) {
    // Frame k is complete once LAMMPS has written walls.txt's row of frame k + 1 (its end of
    // step comes after frame k's dumps), or LAMMPS has ended.
    const auto row = walls_.find(next_step_);
    if (row == walls_.end() || (!finished && walls_.find(next_step_ + every) == walls_.end())) break;
    const std::string grains = io::lammps_frame_path(folder_, io::LammpsFiles::grains, next_step_);
    const std::string contacts = io::lammps_frame_path(folder_, io::LammpsFiles::contacts, next_step_);
    if (!std::filesystem::exists(grains) || !std::filesystem::exists(contacts)) break;  // a run cut short
    {
      io::DumpReader g(grains), c(contacts);
      if (!g.next(grains_frame) || !c.next(contacts_frame)) break;
    }
    if (grains_frame.step != next_step_ || contacts_frame.step != next_step_)
      throw std::runtime_error(grains + ": holds step " + std::to_string(grains_frame.step) + ", expected " +
                               std::to_string(next_step_));
    adopt_frame(s, grains_frame, row->second, x0_, external_fx_, external_fy_);
    adopt_contacts(s, contacts_frame, record_);
    s.step = next_step_;
    s.time = static_cast<double>(next_step_) * s.dt;
    if (const std::string problem = dem::layer_integrity_problem(s); !problem.empty())
      throw dem::BlowUp(problem, s.step);
    ++frames_;
    if (!keep_dumps_) {
      std::filesystem::remove(grains);
      std::filesystem::remove(contacts);
    }
    walls_.erase(row);
    next_step_ += every;
    if (dem::take_sample(run_, record_, observer_)) {
      ++run_.checkpoints;
      observer_.checkpoint(run_);
    }
  }
  return run_.state == dem::RunState::running;
}

LammpsOutcome launch_lammps(const std::string& folder, int ranks, const std::function<void(const std::string&)>& poll) {
  if (ranks < 1 || ranks > 4096)
    throw std::invalid_argument("--ranks = " + std::to_string(ranks) + ": allowed range [1, 4096]");
  if (!lammps_available())
    throw std::runtime_error("--engine lammps: the LAMMPS binary '" + lammps_binary() +
                             "' was not found (scripts/setup.sh installs Debian's lammps; GOUGE_LAMMPS names "
                             "another)");
  std::vector<std::string> args;
  if (ranks > 1) {
    args = {env_or("GOUGE_MPIRUN", "mpirun"), "-n", std::to_string(ranks)};
    if (geteuid() == 0) args.push_back("--allow-run-as-root");
    args.push_back("--oversubscribe");
  }
  args.push_back(lammps_binary());
  for (const char* a : {"-in", io::LammpsFiles::input, "-log", io::LammpsFiles::log, "-screen", "none"})
    args.emplace_back(a);
  LammpsOutcome out;
  for (const auto& a : args) out.command += (out.command.empty() ? "" : " ") + a;

  const double cpu0 = children_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("--engine lammps: fork failed");
  if (pid == 0) {
    if (chdir(folder.c_str()) != 0) _exit(126);
    const int sink = open("lammps.out", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (sink >= 0) dup2(sink, 1), dup2(sink, 2);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0) throw std::runtime_error("--engine lammps: lost the LAMMPS process");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    try {
      if (poll) poll(folder);
    } catch (...) {
      // The caller stops (a bad frame, a stop from a progress callback): so does LAMMPS.
      kill(pid, SIGTERM);
      waitpid(pid, &status, 0);
      throw;
    }
  }
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.cpu_seconds = children_cpu_seconds() - cpu0;
  out.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);

  return out;
}

LammpsOutcome run_lammps_shear(dem::ShearRun& run, const LammpsOptions& o, dem::RunObserver& observer) {
  if (o.ranks < 1 || o.ranks > 4096)
    throw std::invalid_argument("--ranks = " + std::to_string(o.ranks) + ": allowed range [1, 4096]");
  const std::filesystem::path dir(o.folder);
  std::filesystem::create_directories(dir);
  // Outputs of an earlier run in this folder would be taken for this one's.
  remove_outputs(dir, true);
  io::write_lammps_deck(run, o.folder);

  LammpsConverter converter(run, o.folder, observer, o.keep_dumps);
  double convert_seconds = 0.0;
  auto convert = [&](bool finished) {
    const auto c0 = std::chrono::steady_clock::now();
    const std::size_t before = converter.frames();
    converter.convert_ready(finished);
    convert_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    if (o.on_progress && converter.frames() > before) o.on_progress(run.strain());
  };
  LammpsOutcome out = launch_lammps(o.folder, o.ranks, [&](const std::string&) { convert(false); });
  convert(true);
  if (!o.keep_dumps) remove_outputs(dir, false);  // the frames before the start and after the end
  out.frames = converter.frames();
  out.convert_seconds = convert_seconds;
  run.cpu_seconds = out.cpu_seconds;
  run.wall_seconds = out.wall_seconds;
  if (run.state == dem::RunState::running) {
    // LAMMPS ran all its steps without reaching the strain: a time limit (run.max_time) or
    // the step cap; or it failed.
    run.state = out.exit_status == 0 ? dem::RunState::transient : dem::RunState::failed;
  }
  return out;
}

}  // namespace gouge
