#include "coupling/io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "dem/preparation.hpp"

namespace gouge::io {

namespace {

constexpr char magic_run[8] = {'G', 'O', 'U', 'G', 'E', 'C', 'K', 'P'};
constexpr char magic_sample[8] = {'G', 'O', 'U', 'G', 'E', 'S', 'M', 'P'};

std::uint64_t fnv1a(const char* data, std::size_t n) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t k = 0; k < n; ++k) {
    h ^= static_cast<unsigned char>(data[k]);
    h *= 1099511628211ULL;
  }
  return h;
}

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    buffer_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void put(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    if (!v.empty()) buffer_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    buffer_ += s;
  }
  std::string& str() { return buffer_; }

 private:
  std::string buffer_;
};

class Reader {
 public:
  Reader(const std::string& data, std::size_t offset) : data_(data), pos_(offset) {}
  template <class T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
  }
  template <class T>
  void get(std::vector<T>& v) {
    std::uint64_t n = 0;
    get(n);
    need(n * sizeof(T));
    v.resize(n);
    if (n) std::memcpy(v.data(), data_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  void get(std::string& s) {
    std::uint64_t n = 0;
    get(n);
    need(n);
    s = data_.substr(pos_, n);
    pos_ += n;
  }

 private:
  void need(std::size_t n) const {
    if (pos_ + n > data_.size()) throw std::runtime_error("checkpoint is truncated");
  }
  const std::string& data_;
  std::size_t pos_;
};

// One field list for both directions keeps writer and reader in step.
template <class IO, class S>
void system_fields(IO& io, S& s) {
  auto& g = s.grains;
  for (auto* v : {&g.x, &g.y, &g.vx, &g.vy, &g.omega, &g.fx, &g.fy, &g.torque, &g.radius, &g.mass, &g.inv_mass,
                  &g.inv_inertia, &g.inv_contact_mass})
    io(*v);
  io(g.id);
  io(g.free_count);
  io(g.bottom_count);
  io(g.top_count);
  io(s.box.length);
  // Field by field: a struct's padding bytes are undefined and would make the same state
  // give different files.
  io(s.law.kn);
  io(s.law.kt);
  io(s.law.gamma_n);
  io(s.law.gamma_t);
  io(s.law.mu_g);
  io(s.law.allow_attraction);
  io(s.list.skin);
  io(s.list.start);
  io(s.list.partner);
  io(s.list.spring);
  io(s.list.x_ref);
  io(s.list.y_ref);
  io(s.list.thread_rows);
  io(s.list.builds);
  io(s.loading.mode);
  io(s.loading.normal_stress);
  io(s.loading.wall_velocity);
  io(s.loading.shear_stress);
  io(s.top.displacement_x);
  io(s.top.y);
  io(s.top.vx);
  io(s.top.vy);
  io(s.top.mass);
  io(s.top.offset_x);
  io(s.top.contact_fx);
  io(s.top.contact_fy);
  io(s.bottom_y);
  io(s.dt);
  io(s.time);
  io(s.step);
  io(s.threads);
  io(s.background_damping);
}

template <class IO, class R>
void run_fields(IO& io, R& r) {
  system_fields(io, r.system);
  io(r.grid);
  io(r.thickness0);
  io(r.sample_interval);
  io(r.next_sample_step);
  io(r.next_checkpoint_strain);
  io(r.next_trajectory_strain);
  io(r.series);
  io(r.snapshots.time);
  io(r.state);
  io(r.stop_time);
  io(r.stop_strain);
  io(r.cpu_seconds);
  io(r.wall_seconds);
  io(r.checkpoints);
  io(r.trajectory_frames);
}

std::string read_whole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string framed(const char* magic, std::string payload) {
  Writer head;
  head.str().append(magic, 8);
  head.put(checkpoint_version);
  head.put(fnv1a(payload.data(), payload.size()));
  head.put<std::uint64_t>(payload.size());
  return head.str() + payload;
}

/// The payload of a framed file of `magic` whose version lies in [oldest, checkpoint_version];
/// its version in `version`.
std::string unframe(const std::string& path, const std::string& data, const char* magic, std::uint32_t oldest,
                    std::uint32_t& version) {
  constexpr std::size_t header = 8 + 4 + 8 + 8;
  if (data.size() < header || std::memcmp(data.data(), magic, 8) != 0)
    throw std::runtime_error(path + ": not a gouge checkpoint of this kind");
  std::uint64_t checksum, size;
  std::memcpy(&version, data.data() + 8, 4);
  std::memcpy(&checksum, data.data() + 12, 8);
  std::memcpy(&size, data.data() + 20, 8);
  if (version < oldest || version > checkpoint_version)
    throw std::runtime_error(
        path + ": checkpoint version " + std::to_string(version) +
        " was written by a gouge that computes or measures differently; this gouge reads " + "version " +
        std::to_string(checkpoint_version) +
        (oldest < checkpoint_version
             ? " (and " + std::to_string(oldest) + " to " + std::to_string(checkpoint_version - 1) + " on one thread)"
             : std::string()) +
        " (finish the run with the gouge that started it, or start it again)");
  if (data.size() != header + size) throw std::runtime_error(path + ": checkpoint is truncated");
  if (fnv1a(data.data() + header, size) != checksum) throw std::runtime_error(path + ": checkpoint checksum mismatch");
  return data.substr(header);
}

}  // namespace

void save_checkpoint(const std::string& path, const dem::ShearRun& run, const std::string& scene_toml) {
  Writer w;
  w.put(scene_toml);
  auto put = [&](const auto& v) { w.put(v); };
  run_fields(put, run);
  w.put<std::uint64_t>(run.blocks.size());
  for (const auto& b : run.blocks) {
    w.put(b.samples);
    for (const auto* v : {&b.solid_fraction, &b.free_area, &b.area_velocity, &b.stress_xy, &b.stress_yy}) w.put(*v);
  }
  w.put<std::uint64_t>(run.snapshots.velocity_x.size());
  for (std::size_t k = 0; k < run.snapshots.velocity_x.size(); ++k) {
    w.put(run.snapshots.velocity_x[k]);
    w.put(run.snapshots.porosity[k]);
  }
  write_file_atomically(path, framed(magic_run, std::move(w.str())));
}

dem::ShearRun load_checkpoint(const std::string& path, std::string& scene_toml, int resume_threads) {
  const std::string data = read_whole(path);
  std::uint32_t version = 0;
  const std::string payload = unframe(path, data, magic_run, one_thread_checkpoint_version, version);
  if (version < checkpoint_version && resume_threads != 1)
    throw std::runtime_error(path + ": checkpoint version " + std::to_string(version) +
                             " resumes on one thread only (" + "this gouge computes as version " +
                             std::to_string(version) +
                             " on one thread, differently on more): resume it with --threads 1");
  Reader r(payload, 0);
  r.get(scene_toml);
  dem::ShearRun run;
  auto get = [&](auto& v) { r.get(v); };
  run_fields(get, run);
  std::uint64_t blocks = 0;
  r.get(blocks);
  run.blocks.resize(blocks);
  for (auto& b : run.blocks) {
    r.get(b.samples);
    for (auto* v : {&b.solid_fraction, &b.free_area, &b.area_velocity, &b.stress_xy, &b.stress_yy}) r.get(*v);
  }
  std::uint64_t frames = 0;
  r.get(frames);
  run.snapshots.velocity_x.resize(frames);
  run.snapshots.porosity.resize(frames);
  for (std::size_t k = 0; k < frames; ++k) {
    r.get(run.snapshots.velocity_x[k]);
    r.get(run.snapshots.porosity[k]);
  }
  return run;
}

void save_sample(const std::string& path, const dem::System& system) {
  Writer w;
  auto put = [&](const auto& v) { w.put(v); };
  system_fields(put, system);
  write_file_atomically(path, framed(magic_sample, std::move(w.str())));
}

dem::System load_sample(const std::string& path) {
  const std::string data = read_whole(path);
  // A sample is prepared on one thread: any version whose one-thread engine is this one's.
  std::uint32_t version = 0;
  const std::string payload = unframe(path, data, magic_sample, one_thread_checkpoint_version, version);
  Reader r(payload, 0);
  dem::System s;
  auto get = [&](auto& v) { r.get(v); };
  system_fields(get, s);
  return s;
}

std::string sample_cache_path(const dem::SampleSpec& spec, const std::string& cache_dir) {
  Writer key;
  // Field by field: structs with padding would hash undefined bytes.
  for (double v : {spec.law.kn, spec.law.kt, spec.law.gamma_n, spec.law.gamma_t, spec.law.mu_g, spec.sizes.spread,
                   spec.sizes.width, spec.layer.length, spec.layer.thickness, spec.walls.spacing})
    key.put(v);
  key.put<std::uint8_t>(spec.law.allow_attraction);
  key.put<std::uint8_t>(spec.walls.touching);
  key.put(spec.seed);
  key.put(spec.preparation_stress);
  key.put(spec.preshear_strain);
  key.put(spec.preshear_inertial_number);
  key.put(spec.preshear_slow_inertial_number);
  key.put(spec.preshear_slow_strain);
  key.put(one_thread_checkpoint_version);  // the sample is prepared on one thread
  key.put(dem::preparation_version);
  char name[64];
  std::snprintf(name, sizeof name, "sample-%016llx.bin",
                static_cast<unsigned long long>(fnv1a(key.str().data(), key.str().size())));
  return (std::filesystem::path(cache_dir) / name).string();
}

std::string default_cache_dir() {
  std::filesystem::path dir;
  if (const char* env = std::getenv("GOUGE_CACHE_DIR"); env && *env)
    dir = env;
  else if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    dir = std::filesystem::path(xdg) / "gouge";
  else if (const char* home = std::getenv("HOME"); home && *home)
    dir = std::filesystem::path(home) / ".cache" / "gouge";
  else
    dir = ".gouge-cache";
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace gouge::io
