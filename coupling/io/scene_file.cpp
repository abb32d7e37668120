#include "coupling/io/scene_file.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace gouge {

namespace {

/// The keys a table allows: views of literals, so that checking a scene allocates nothing.
using Keys = std::initializer_list<std::string_view>;

/// The allowed keys for a message, sorted.
template <class Range>
std::string joined(const Range& keys) {
  std::vector<std::string> sorted(keys.begin(), keys.end());
  std::sort(sorted.begin(), sorted.end());
  std::string s;
  for (const auto& k : sorted) s += (s.empty() ? "" : ", ") + k;
  return s;
}

template <class Range>
void check_keys(const toml::table& table, std::string_view prefix, const Range& allowed) {
  for (auto&& [key, node] : table) {
    const std::string_view name = key.str();
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
      throw std::invalid_argument("unknown key " + std::string(prefix) + std::string(name) + " (allowed in [" +
                                  std::string(prefix.substr(0, prefix.empty() ? 0 : prefix.size() - 1)) +
                                  "]: " + joined(allowed) + ")");
  }
}

void check_keys(const toml::table& table, std::string_view prefix, Keys allowed) {
  check_keys<Keys>(table, prefix, allowed);
}

const toml::table* subtable(const toml::table& root, const std::string& name) {
  const toml::node* node = root.get(name);
  if (!node) return nullptr;
  if (!node->is_table()) throw std::invalid_argument(name + ": expected a table [" + name + "]");
  return node->as_table();
}

void read_number(const toml::table* t, std::string_view prefix, std::string_view key, double& out) {
  if (!t) return;
  const toml::node* node = t->get(key);
  if (!node) return;
  if (auto v = node->value<double>()) {
    if (!std::isfinite(*v))
      throw std::invalid_argument(std::string(prefix) + std::string(key) + " = " + std::to_string(*v) +
                                  ": expected a finite number");
    out = *v;
    return;
  }
  throw std::invalid_argument(std::string(prefix) + std::string(key) + ": expected a number");
}

void read_optional(const toml::table* t, std::string_view prefix, std::string_view key, std::optional<double>& out) {
  if (!t || !t->get(key)) return;
  double v = 0;
  read_number(t, prefix, key, v);
  out = v;
}

void read_count(const toml::table* t, std::string_view prefix, std::string_view key, double& out) {
  read_number(t, prefix, key, out);
  if (out != static_cast<double>(static_cast<long long>(out)))
    throw std::invalid_argument(std::string(prefix) + std::string(key) + ": expected an integer");
}

void read_string(const toml::table* t, std::string_view prefix, std::string_view key, std::string& out) {
  if (!t) return;
  const toml::node* node = t->get(key);
  if (!node) return;
  if (auto v = node->value<std::string>()) {
    out = *v;
    return;
  }
  throw std::invalid_argument(std::string(prefix) + std::string(key) + ": expected a string");
}

void read_bool(const toml::table* t, std::string_view prefix, std::string_view key, bool& out) {
  if (!t) return;
  const toml::node* node = t->get(key);
  if (!node) return;
  if (auto v = node->value<bool>()) {
    out = *v;
    return;
  }
  throw std::invalid_argument(std::string(prefix) + std::string(key) + ": expected true or false");
}

/// Apply "a.b.c=value": the value is read as TOML, or taken as a string if it is not TOML.
/// A value in TOML's plain decimal float form, [+-](0 | [1-9][0-9]*) then a fraction .[0-9]+
/// and/or an exponent [eE][+-][0-9]+ (at least one of the two), read as TOML reads it (the
/// correctly rounded double, which strtod gives): the common case of a sweep's values without
/// a TOML parse per value (half of building a sweep point). Anything else (integers, '_',
/// inf, nan, other forms, out of range): nullopt, and the caller parses it as TOML.
std::optional<toml::value<double>> plain_float(const std::string& text) {
  const char* c = text.c_str();
  auto digits = [&c] {
    const char* start = c;
    while (*c >= '0' && *c <= '9') ++c;
    return c - start;
  };
  if (*c == '+' || *c == '-') ++c;
  const char* integer = c;
  const auto integer_digits = digits();
  if (integer_digits == 0 || (integer_digits > 1 && *integer == '0')) return std::nullopt;
  bool fraction_or_exponent = false;
  if (*c == '.') {
    ++c;
    if (digits() == 0) return std::nullopt;
    fraction_or_exponent = true;
  }
  if (*c == 'e' || *c == 'E') {
    ++c;
    if (*c == '+' || *c == '-') ++c;
    if (digits() == 0) return std::nullopt;
    fraction_or_exponent = true;
  }
  if (*c != '\0' || !fraction_or_exponent) return std::nullopt;
  errno = 0;
  const double value = std::strtod(text.c_str(), nullptr);
  if (errno == ERANGE || !std::isfinite(value)) return std::nullopt;
  return toml::value<double>(value);
}

void apply_override(toml::table& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--set " + assignment + ": expected key=value, e.g. loading.normal_stress=1e-3");
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  std::vector<std::string> parts;  // the path split at its dots, as std::getline would
  for (std::size_t from = 0; from < path.size();) {
    const std::size_t dot = std::min(path.find('.', from), path.size());
    parts.push_back(path.substr(from, dot - from));
    from = dot + 1;
  }
  toml::table* table = &root;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    toml::node* node = table->get(parts[k]);
    if (!node) {
      table->insert(parts[k], toml::table{});
      node = table->get(parts[k]);
    }
    if (!node->is_table()) throw std::invalid_argument("--set " + path + ": " + parts[k] + " is not a table");
    table = node->as_table();
  }
  if (const std::optional<toml::value<double>> number = plain_float(text)) {
    table->insert_or_assign(parts.back(), *number);
    return;
  }
  try {
    toml::table parsed = toml::parse("value = " + text);
    table->insert_or_assign(parts.back(), *parsed.get("value"));
  } catch (const toml::parse_error&) {
    table->insert_or_assign(parts.back(), text);
  }
}

continuum::WallKind wall_kind(const std::string& name, const std::string& key) {
  if (name == "dirichlet") return continuum::WallKind::dirichlet;
  if (name == "neumann") return continuum::WallKind::neumann;
  if (name == "robin") return continuum::WallKind::robin;
  throw std::invalid_argument(key + " = \"" + name + "\": allowed dirichlet, neumann, robin");
}

constexpr std::array<std::string_view, 5> wall_keys = {"wall_condition", "wall_fluidity", "wall_friction",
                                                       "wall_fluidity_ratio", "robin_length"};

void read_wall(const toml::table* t, const std::string& prefix, continuum::WallCondition& w) {
  if (!t) return;
  std::string kind = continuum::to_string(w.kind);
  read_string(t, prefix, "wall_condition", kind);
  w.kind = wall_kind(kind, prefix + "wall_condition");
  read_number(t, prefix, "wall_fluidity", w.fluidity);
  read_optional(t, prefix, "wall_friction", w.wall_friction);
  read_optional(t, prefix, "wall_fluidity_ratio", w.fluidity_ratio);
  read_number(t, prefix, "robin_length", w.robin_length);
}

/// [grains]: the contact law and the size distribution.
void read_grains(const toml::table& root, dem::SampleSpec& sample) {
  const toml::table* grains = subtable(root, "grains");
  if (grains)
    check_keys(
        *grains, "grains.",
        {"kn", "kt", "gamma_n", "gamma_t", "mu_g", "size_spread", "size_width", "allow_attraction", "restitution"});
  read_number(grains, "grains.", "kn", sample.law.kn);
  read_number(grains, "grains.", "kt", sample.law.kt);
  read_number(grains, "grains.", "gamma_n", sample.law.gamma_n);
  read_number(grains, "grains.", "gamma_t", sample.law.gamma_t);
  read_number(grains, "grains.", "mu_g", sample.law.mu_g);
  read_number(grains, "grains.", "size_spread", sample.sizes.spread);
  read_number(grains, "grains.", "size_width", sample.sizes.width);
  read_bool(grains, "grains.", "allow_attraction", sample.law.allow_attraction);
  if (grains && grains->get("restitution")) {
    if (grains->get("gamma_n"))
      throw std::invalid_argument("grains.restitution and grains.gamma_n: give one of them, not both");
    double e = 0;
    read_number(grains, "grains.", "restitution", e);
    sample.law.gamma_n = dem::gamma_n_for_restitution(e, sample.law.kn, 0.5, sample.law.allow_attraction);
  }
}

/// [layer]: the layer's shape and preparation.
void read_layer(const toml::table& root, dem::SampleSpec& sample) {
  const toml::table* layer = subtable(root, "layer");
  if (layer)
    check_keys(*layer, "layer.",
               {"length", "thickness", "preparation_stress", "preshear_strain", "preshear_inertial_number",
                "preshear_slow_inertial_number", "preshear_slow_strain"});
  read_number(layer, "layer.", "length", sample.layer.length);
  read_number(layer, "layer.", "thickness", sample.layer.thickness);
  read_number(layer, "layer.", "preparation_stress", sample.preparation_stress);
  read_number(layer, "layer.", "preshear_strain", sample.preshear_strain);
  read_number(layer, "layer.", "preshear_inertial_number", sample.preshear_inertial_number);
  read_number(layer, "layer.", "preshear_slow_inertial_number", sample.preshear_slow_inertial_number);
  read_number(layer, "layer.", "preshear_slow_strain", sample.preshear_slow_strain);
}

/// [walls]: the wall grains' spacing.
void read_walls(const toml::table& root, dem::SampleSpec& sample) {
  const toml::table* walls = subtable(root, "walls");
  if (walls) {
    check_keys(*walls, "walls.", {"spacing"});
    if (const toml::node* node = walls->get("spacing")) {
      if (auto text = node->value<std::string>()) {
        if (*text != "touching")
          throw std::invalid_argument("walls.spacing = \"" + *text +
                                      "\": allowed a number in [0.5, 3.0] or \"touching\"");
        sample.walls.touching = true;
      } else {
        read_number(walls, "walls.", "spacing", sample.walls.spacing);
      }
    }
  }
}

/// [loading]: rate or stress, with the defaults of each.
void read_loading(const toml::table& root, Scene& scene) {
  const toml::table* loading = subtable(root, "loading");
  if (loading)
    check_keys(*loading, "loading.", {"mode", "normal_stress", "wall_velocity", "stress_ratio", "inertial_number"});
  std::string mode = "rate";
  read_string(loading, "loading.", "mode", mode);
  if (mode == "rate")
    scene.dem.loading.mode = dem::LoadingMode::rate;
  else if (mode == "stress")
    scene.dem.loading.mode = dem::LoadingMode::stress;
  else
    throw std::invalid_argument("loading.mode = \"" + mode + "\": allowed \"rate\" or \"stress\"");
  read_number(loading, "loading.", "normal_stress", scene.dem.loading.normal_stress);
  read_optional(loading, "loading.", "wall_velocity", scene.dem.loading.wall_velocity);
  read_optional(loading, "loading.", "inertial_number", scene.dem.loading.inertial_number);
  read_optional(loading, "loading.", "stress_ratio", scene.dem.loading.stress_ratio);
  if (!loading ||
      (!loading->get("wall_velocity") && !loading->get("inertial_number") && !loading->get("stress_ratio"))) {
    if (scene.dem.loading.mode == dem::LoadingMode::rate)
      scene.dem.loading.wall_velocity = 1e-3;
    else
      scene.dem.loading.stress_ratio = 0.28;
  }
}

/// [run]: the run's length, step, sampling, stop and steady-state settings (and the seed).
void read_run(const toml::table& root, dem::RunSpec& r, dem::SampleSpec& sample) {
  const toml::table* run = subtable(root, "run");
  if (run)
    check_keys(*run, "run.",
               {"strain",
                "seed",
                "checkpoint_every",
                "time_step",
                "skin",
                "sample_every",
                "snapshot_every",
                "samples_per_block",
                "wall_exclusion",
                "max_overlap",
                "stop_inertial_number",
                "stop_window",
                "max_time",
                "trajectory_every",
                "initial_velocity",
                "initial_inertial_number",
                "steady_drift_z",
                "steady_min_samples",
                "until_steady",
                "max_strain"});
  read_number(run, "run.", "strain", r.strain);
  double seed = static_cast<double>(sample.seed);
  read_count(run, "run.", "seed", seed);
  if (seed < 0) throw std::invalid_argument("run.seed = " + std::to_string(seed) + ": allowed range >= 0");
  sample.seed = static_cast<std::uint64_t>(seed);
  read_number(run, "run.", "checkpoint_every", r.checkpoint_every);
  read_number(run, "run.", "time_step", r.time_step);
  read_number(run, "run.", "skin", r.skin);
  read_number(run, "run.", "sample_every", r.sample_every);
  read_number(run, "run.", "snapshot_every", r.snapshot_every);
  double spb = static_cast<double>(r.samples_per_block);
  read_count(run, "run.", "samples_per_block", spb);
  if (spb < 1) throw std::invalid_argument("run.samples_per_block = " + std::to_string(spb) + ": allowed range >= 1");
  r.samples_per_block = static_cast<std::size_t>(spb);
  read_number(run, "run.", "wall_exclusion", r.wall_exclusion);
  read_number(run, "run.", "max_overlap", r.max_overlap);
  read_number(run, "run.", "stop_inertial_number", r.stop_inertial_number);
  read_number(run, "run.", "stop_window", r.stop_window);
  read_number(run, "run.", "max_time", r.max_time);
  read_number(run, "run.", "trajectory_every", r.trajectory_every);
  read_number(run, "run.", "initial_velocity", r.initial_velocity);
  read_number(run, "run.", "initial_inertial_number", r.initial_inertial_number);
  read_number(run, "run.", "steady_drift_z", r.steady_drift_z);
  read_number(run, "run.", "steady_min_samples", r.steady_min_samples);
  read_bool(run, "run.", "until_steady", r.until_steady);
  read_number(run, "run.", "max_strain", r.max_strain);
}

/// [laws]: Eqs. 5, 6, 8 and 12.
void read_laws(const toml::table& root, continuum::Laws& laws_out) {
  const toml::table* laws = subtable(root, "laws");
  if (laws)
    check_keys(
        *laws, "laws.",
        {"mu_qs", "mu_a", "mu_b", "phi_qs", "phi_a", "phi_b", "c_N", "sbc_exponent", "critical_porosity_excess"});
  read_number(laws, "laws.", "mu_qs", laws_out.friction.mu_qs);
  read_number(laws, "laws.", "mu_a", laws_out.friction.a);
  read_number(laws, "laws.", "mu_b", laws_out.friction.b);
  read_number(laws, "laws.", "phi_qs", laws_out.dilatancy.phi_qs);
  read_number(laws, "laws.", "phi_a", laws_out.dilatancy.a);
  read_number(laws, "laws.", "phi_b", laws_out.dilatancy.b);
  read_number(laws, "laws.", "c_N", laws_out.c_N);
  read_number(laws, "laws.", "sbc_exponent", laws_out.sbc_exponent);
  read_number(laws, "laws.", "critical_porosity_excess", laws_out.critical_porosity_excess);
}

/// [model]: the continuum model, its solver settings and its walls.
void read_model(const toml::table& root, continuum::ModelSpec& m) {
  const toml::table* model = subtable(root, "model");
  if (model) {
    static const std::vector<std::string_view> allowed = [] {
      std::vector<std::string_view> keys = {"kind",
                                            "cells",
                                            "nonlocal_amplitude",
                                            "local_law",
                                            "nonlocal_exponent",
                                            "fluidity_form",
                                            "dilatancy_barrier",
                                            "fluidity_time",
                                            "dilatancy_strain",
                                            "end_strain",
                                            "relative_tolerance",
                                            "absolute_tolerance",
                                            "residual_tolerance",
                                            "max_iterations",
                                            "auto_accuracy",
                                            "auto_profile_accuracy",
                                            "jacobian",
                                            "top",
                                            "bottom"};
      keys.insert(keys.end(), wall_keys.begin(), wall_keys.end());
      return keys;
    }();
    check_keys(*model, "model.", allowed);
    std::string kind = "ngf";
    read_string(model, "model.", "kind", kind);
    m.kind = continuum::model_kind_named(kind, "model.kind");
    double cells = m.cells;
    read_count(model, "model.", "cells", cells);
    if (cells < 3 || cells > 1e6)
      throw std::invalid_argument("model.cells = " + std::to_string(cells) + ": allowed range [3, 1e6]");
    m.cells = static_cast<int>(cells);
    read_number(model, "model.", "nonlocal_amplitude", m.nonlocal_amplitude);
    read_number(model, "model.", "nonlocal_exponent", m.nonlocal_exponent);
    std::string jacobian = "exact";
    read_string(model, "model.", "jacobian", jacobian);
    if (jacobian == "exact" || jacobian == "difference_quotient")
      m.exact_jacobian = jacobian == "exact";
    else
      throw std::invalid_argument("model.jacobian = \"" + jacobian + "\": allowed exact, difference_quotient");
    std::string form = "kamrin_koval";
    read_string(model, "model.", "fluidity_form", form);
    if (form == "kamrin_koval")
      m.form = continuum::FluidityForm::kamrin_koval;
    else if (form == "henann_kamrin")
      m.form = continuum::FluidityForm::henann_kamrin;
    else
      throw std::invalid_argument("model.fluidity_form = \"" + form + "\": allowed kamrin_koval, henann_kamrin");
    std::string local = m.local_law == continuum::LocalRheology::eq6 ? "eq6" : "eq5";
    read_string(model, "model.", "local_law", local);
    if (local == "eq5")
      m.local_law = continuum::LocalRheology::eq5;
    else if (local == "eq6")
      m.local_law = continuum::LocalRheology::eq6;
    else
      throw std::invalid_argument("model.local_law = \"" + local + "\": allowed eq5, eq6");
    read_number(model, "model.", "dilatancy_barrier", m.dilatancy_barrier);
    read_number(model, "model.", "fluidity_time", m.fluidity_time);
    read_number(model, "model.", "dilatancy_strain", m.dilatancy_strain);
    read_number(model, "model.", "end_strain", m.end_strain);
    read_number(model, "model.", "relative_tolerance", m.relative_tolerance);
    read_number(model, "model.", "absolute_tolerance", m.absolute_tolerance);
    read_number(model, "model.", "residual_tolerance", m.residual_tolerance);
    double iterations = m.max_iterations;
    read_count(model, "model.", "max_iterations", iterations);
    m.max_iterations = static_cast<int>(std::max(-1.0, std::min(iterations, 1e9)));
    read_number(model, "model.", "auto_accuracy", m.auto_accuracy);
    read_number(model, "model.", "auto_profile_accuracy", m.auto_profile_accuracy);
    read_wall(model, "model.", m.bottom);
    m.top = m.bottom;
    for (const char* side : {"bottom", "top"}) {
      const toml::table* w = subtable(*model, side);
      if (!w) continue;
      const std::string prefix = std::string("model.") + side + ".";
      check_keys(*w, prefix, wall_keys);
      read_wall(w, prefix, side == std::string("top") ? m.top : m.bottom);
    }
  }
}

Scene scene_from_table(const toml::table& root) {
  check_keys(root, "", {"grains", "layer", "walls", "loading", "run", "laws", "model"});
  Scene scene;
  auto& sample = scene.dem.sample;
  read_grains(root, sample);
  read_layer(root, sample);
  read_walls(root, sample);
  read_loading(root, scene);
  read_run(root, scene.dem.run, sample);
  read_laws(root, scene.laws);
  read_model(root, scene.model);
  if (scene.model.kind == continuum::ModelKind::localizing) scene.model.form = continuum::FluidityForm::henann_kamrin;
  dem::resolve_defaults(scene.dem);
  try {
    dem::validate(scene.dem);
    continuum::validate(scene.model, scene.laws);
  } catch (const std::invalid_argument& e) {
    // A value the scene did not write is a default: say so, and how to set it.
    const std::string message = e.what();
    const std::string key = message.substr(0, message.find_first_of(" :"));
    if (key.find('.') != std::string::npos && !root.at_path(key))
      throw std::invalid_argument(message + " (" + key +
                                  " was not given: this is its default; set it in the scene or with --set " + key +
                                  "=...)");
    throw;
  }
  return scene;
}

}  // namespace

namespace {

toml::table parse_table(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source << ": TOML syntax error at line " << e.source().begin.line << ": " << e.description();
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

Scene parse_scene(const std::string& text, const std::vector<std::string>& overrides, const std::string& source) {
  toml::table root = parse_table(text, source);
  for (const auto& o : overrides) apply_override(root, o);
  return scene_from_table(root);
}

struct SceneTemplate::Table {
  toml::table root;
};

SceneTemplate::SceneTemplate(const std::string& text, const std::string& source)
    : table_(std::make_shared<const Table>(Table{parse_table(text, source)})) {}

Scene SceneTemplate::with(const std::vector<std::string>& overrides) const {
  toml::table root = table_->root;
  for (const auto& o : overrides) apply_override(root, o);
  return scene_from_table(root);
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": scene file not found or unreadable");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_scene(buffer.str(), overrides, path);
}

std::string to_toml(const Scene& s) {
  const auto& sample = s.dem.sample;
  toml::table grains{{"kn", sample.law.kn},
                     {"kt", sample.law.kt},
                     {"gamma_n", sample.law.gamma_n},
                     {"gamma_t", sample.law.gamma_t},
                     {"mu_g", sample.law.mu_g},
                     {"size_spread", sample.sizes.spread},
                     {"size_width", sample.sizes.width},
                     {"allow_attraction", sample.law.allow_attraction}};
  toml::table layer{{"length", sample.layer.length},
                    {"thickness", sample.layer.thickness},
                    {"preparation_stress", sample.preparation_stress},
                    {"preshear_strain", sample.preshear_strain},
                    {"preshear_inertial_number", sample.preshear_inertial_number},
                    {"preshear_slow_inertial_number", sample.preshear_slow_inertial_number},
                    {"preshear_slow_strain", sample.preshear_slow_strain}};
  toml::table walls;
  if (sample.walls.touching)
    walls.insert("spacing", "touching");
  else
    walls.insert("spacing", sample.walls.spacing);
  toml::table loading{{"mode", s.dem.loading.mode == dem::LoadingMode::rate ? "rate" : "stress"},
                      {"normal_stress", s.dem.loading.normal_stress}};
  if (s.dem.loading.wall_velocity) loading.insert("wall_velocity", *s.dem.loading.wall_velocity);
  if (s.dem.loading.inertial_number) loading.insert("inertial_number", *s.dem.loading.inertial_number);
  if (s.dem.loading.stress_ratio) loading.insert("stress_ratio", *s.dem.loading.stress_ratio);
  const auto& r = s.dem.run;
  toml::table run{{"strain", r.strain},
                  {"seed", static_cast<int64_t>(sample.seed)},
                  {"checkpoint_every", r.checkpoint_every},
                  {"time_step", r.time_step},
                  {"skin", r.skin},
                  {"sample_every", r.sample_every},
                  {"snapshot_every", r.snapshot_every},
                  {"samples_per_block", static_cast<int64_t>(r.samples_per_block)},
                  {"wall_exclusion", r.wall_exclusion},
                  {"max_overlap", r.max_overlap},
                  {"stop_inertial_number", r.stop_inertial_number},
                  {"stop_window", r.stop_window},
                  {"max_time", r.max_time},
                  {"trajectory_every", r.trajectory_every},
                  {"initial_velocity", r.initial_velocity},
                  {"initial_inertial_number", r.initial_inertial_number},
                  {"steady_drift_z", r.steady_drift_z},
                  {"steady_min_samples", r.steady_min_samples},
                  {"until_steady", r.until_steady},
                  {"max_strain", r.max_strain}};
  toml::table laws{{"mu_qs", s.laws.friction.mu_qs},
                   {"mu_a", s.laws.friction.a},
                   {"mu_b", s.laws.friction.b},
                   {"phi_qs", s.laws.dilatancy.phi_qs},
                   {"phi_a", s.laws.dilatancy.a},
                   {"phi_b", s.laws.dilatancy.b},
                   {"c_N", s.laws.c_N},
                   {"sbc_exponent", s.laws.sbc_exponent},
                   {"critical_porosity_excess", s.laws.critical_porosity_excess}};
  auto wall_table = [](const continuum::WallCondition& w) {
    toml::table t{{"wall_condition", continuum::to_string(w.kind)},
                  {"wall_fluidity", w.fluidity},
                  {"robin_length", w.robin_length}};
    if (w.wall_friction) t.insert("wall_friction", *w.wall_friction);
    if (w.fluidity_ratio) t.insert("wall_fluidity_ratio", *w.fluidity_ratio);
    return t;
  };
  const auto& m = s.model;
  toml::table model{
      {"kind", continuum::to_string(m.kind)},
      {"cells", m.cells},
      {"nonlocal_amplitude", m.nonlocal_amplitude},
      {"local_law", m.local_law == continuum::LocalRheology::eq6 ? "eq6" : "eq5"},
      {"nonlocal_exponent", m.nonlocal_exponent},
      {"fluidity_form", m.form == continuum::FluidityForm::kamrin_koval ? "kamrin_koval" : "henann_kamrin"},
      {"dilatancy_barrier", m.dilatancy_barrier},
      {"fluidity_time", m.fluidity_time},
      {"dilatancy_strain", m.dilatancy_strain},
      {"end_strain", m.end_strain},
      {"relative_tolerance", m.relative_tolerance},
      {"absolute_tolerance", m.absolute_tolerance},
      {"residual_tolerance", m.residual_tolerance},
      {"max_iterations", m.max_iterations},
      {"auto_accuracy", m.auto_accuracy},
      {"auto_profile_accuracy", m.auto_profile_accuracy},
      {"jacobian", m.exact_jacobian ? "exact" : "difference_quotient"},
      {"bottom", wall_table(m.bottom)},
      {"top", wall_table(m.top)}};
  toml::table root{{"grains", grains}, {"layer", layer}, {"walls", walls}, {"loading", loading},
                   {"run", run},       {"laws", laws},   {"model", model}};
  std::ostringstream out;
  out << root << "\n";
  return out.str();
}

namespace {
void apply_fit_model_table(Scene& scene, const toml::table& root);
}  // namespace

void apply_fit_file(Scene& scene, const std::string& fit_path) {
  toml::table root;
  try {
    root = toml::parse_file(fit_path);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(fit_path + ": not a readable fit file (" + std::string(e.description()) + ")");
  }
  const toml::table* laws = subtable(root, "laws");
  if (!laws) throw std::invalid_argument(fit_path + ": no [laws] table");
  read_number(laws, "laws.", "mu_qs", scene.laws.friction.mu_qs);
  read_number(laws, "laws.", "mu_a", scene.laws.friction.a);
  read_number(laws, "laws.", "mu_b", scene.laws.friction.b);
  read_number(laws, "laws.", "phi_qs", scene.laws.dilatancy.phi_qs);
  read_number(laws, "laws.", "phi_a", scene.laws.dilatancy.a);
  read_number(laws, "laws.", "phi_b", scene.laws.dilatancy.b);
  read_number(laws, "laws.", "c_N", scene.laws.c_N);
  read_number(laws, "laws.", "critical_porosity_excess", scene.laws.critical_porosity_excess);
  apply_fit_model_table(scene, root);
  continuum::validate(scene.model, scene.laws);
}

void apply_fit_model(Scene& scene, const std::string& fit_path) {
  toml::table root;
  try {
    root = toml::parse_file(fit_path);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(fit_path + ": not a readable fit file (" + std::string(e.description()) + ")");
  }
  if (!subtable(root, "model")) throw std::invalid_argument(fit_path + ": no [model] table");
  apply_fit_model_table(scene, root);
  continuum::validate(scene.model, scene.laws);
}

namespace {

void apply_fit_model_table(Scene& scene, const toml::table& root) {
  // NGF parameters from the DEM's tails or profiles, when the fit wrote them.
  if (const toml::table* model = subtable(root, "model")) {
    read_number(model, "model.", "nonlocal_amplitude", scene.model.nonlocal_amplitude);
    read_number(model, "model.", "nonlocal_exponent", scene.model.nonlocal_exponent);
    std::optional<double> ratio;
    read_optional(model, "model.", "wall_fluidity_ratio", ratio);
    if (ratio) scene.model.bottom.fluidity_ratio = scene.model.top.fluidity_ratio = ratio;
    // Each wall's own ratio (gouge fit --model ngf), as a Dirichlet g_w = ratio x g_loc(mu).
    std::optional<double> bottom, top;
    read_optional(model, "model.", "wall_fluidity_ratio_bottom", bottom);
    read_optional(model, "model.", "wall_fluidity_ratio_top", top);
    if (bottom) scene.model.bottom = {continuum::WallKind::dirichlet, scene.model.bottom.fluidity, {}, bottom, 1.0};
    if (top) scene.model.top = {continuum::WallKind::dirichlet, scene.model.top.fluidity, {}, top, 1.0};
  }
}

}  // namespace

}  // namespace gouge
