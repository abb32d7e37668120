// gouge from Python (docs/python.md): the paper's laws as vectorised numpy functions, steady
// and transient continuum solves, threaded sweeps, in-process DEM runs and result files, all
// through the C++ the command line uses (no second implementation). Solves, sweeps, DEM runs
// and file reads release the GIL.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "continuum/fluidity.hpp"
#include "continuum/laws.hpp"
#include "coupling/analysis/localization.hpp"
#include "coupling/cli/dem_command.hpp"
#include "coupling/cli/stop_signals.hpp"
#include "coupling/io/result_reader.hpp"
#include "coupling/io/scene_file.hpp"
#include "coupling/runs/continuum_run.hpp"
#include "coupling/runs/continuum_sweep.hpp"
#include "coupling/runs/dem_result.hpp"

namespace py = pybind11;

namespace gouge::python {

namespace {

/// The laws of a scene or a fit file, with the fit's 95% intervals when read from one.
struct Laws {
  continuum::Laws laws;
  std::map<std::string, std::pair<double, double>> ci95;
  std::string source = "defaults (the paper's fits)";
};

// ---- scenes from Python values ----

void insert_value(toml::table& table, const std::string& key, const py::handle& value, const std::string& path);

toml::array array_of(const py::sequence& items, const std::string& path) {
  toml::array out;
  for (const py::handle item : items) {
    toml::table holder;
    insert_value(holder, "x", item, path);
    out.push_back(*holder.get("x"));
  }
  return out;
}

toml::table table_of(const py::dict& dict, const std::string& prefix) {
  toml::table out;
  for (const auto& [k, v] : dict) {
    if (!py::isinstance<py::str>(k))
      throw py::type_error("scene: key " + py::repr(k).cast<std::string>() + " is not a string");
    std::string key = k.cast<std::string>();
    // "layer.thickness": 96 at any level is the same as {"layer": {"thickness": 96}}.
    toml::table* into = &out;
    std::string path = prefix;
    for (std::size_t dot; (dot = key.find('.')) != std::string::npos; key = key.substr(dot + 1)) {
      const std::string part = key.substr(0, dot);
      path += part + ".";
      auto* node = into->get(part);
      if (!node) node = into->insert(part, toml::table{}).first->second.as_table();
      if (!node->is_table()) throw std::invalid_argument(path + ": both a value and a table");
      into = node->as_table();
    }
    insert_value(*into, key, v, path);
  }
  return out;
}

void insert_value(toml::table& table, const std::string& key, const py::handle& v, const std::string& path) {
  if (py::isinstance<py::bool_>(v) || py::type::of(v).attr("__name__").cast<std::string>() == "bool_")
    table.insert_or_assign(key, v.cast<bool>());
  else if (py::isinstance<py::int_>(v) || (py::hasattr(v, "__index__") && !py::isinstance<py::float_>(v)))
    table.insert_or_assign(key, py::int_(py::reinterpret_borrow<py::object>(v)).cast<std::int64_t>());
  else if (py::isinstance<py::float_>(v) || py::hasattr(v, "__float__"))
    table.insert_or_assign(key, py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>());
  else if (py::isinstance<py::str>(v))
    table.insert_or_assign(key, v.cast<std::string>());
  else if (py::isinstance<py::dict>(v))
    table.insert_or_assign(key, table_of(v.cast<py::dict>(), path + key + "."));
  else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v))
    table.insert_or_assign(key, array_of(v.cast<py::sequence>(), path + key));
  else
    throw py::type_error(path + key + ": a number, string, bool, list or table was expected, not " +
                         py::type::of(v).attr("__name__").cast<std::string>());
}

std::string toml_text(const toml::table& table) {
  std::ostringstream out;
  out << table;
  return out.str();
}

/// A value as the TOML literal `--set key=value` takes.
std::string literal(const py::handle& v) {
  toml::table holder;
  insert_value(holder, "x", v, "");
  std::ostringstream out;
  out << holder;
  const std::string text = out.str();  // "x = <literal>"
  return text.substr(text.find('=') + 2);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": scene file not found or unreadable");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// The scene's TOML text and a name for messages: a dict (keys as in the TOML, nested or
/// dotted) or the path of a TOML file.
/// A result (DEM, continuum, or another engine's file in gouge's layout) as numpy arrays.
struct Result {
  std::string path, engine, state, scene_toml;
  py::dict summary, profiles, series;
  py::object snapshot_velocity = py::none(), snapshot_porosity = py::none();
};

/// A result's stored scene (the run's full effective scene), named by its file.
std::pair<std::string, std::string> result_scene(const py::object& scene) {
  const Result& r = scene.cast<const Result&>();
  return {r.scene_toml, r.path.empty() ? "result scene" : r.path + ":/scene"};
}

std::pair<std::string, std::string> scene_source(const py::object& scene) {
  if (py::isinstance<Result>(scene)) return result_scene(scene);
  if (py::isinstance<py::dict>(scene)) return {toml_text(table_of(scene.cast<py::dict>(), "")), "scene dict"};
  if (py::isinstance<py::str>(scene) || py::hasattr(scene, "__fspath__")) {
    const std::string path = py::module_::import("os").attr("fspath")(scene).cast<std::string>();
    return {read_text(path), path};
  }
  throw py::type_error("scene: a dict of scene keys, the path of a TOML scene file or a Result was expected");
}

Scene make_scene(const py::object& scene, const std::vector<std::string>& sets, const py::object& laws) {
  const auto [text, source] = scene_source(scene);
  Scene s = parse_scene(text, sets, source);
  if (!laws.is_none()) {
    if (py::isinstance<Laws>(laws))
      s.laws = laws.cast<const Laws&>().laws;
    else
      apply_fit_file(s, py::str(laws).cast<std::string>());
    continuum::validate(s.model, s.laws);
  }
  return s;
}

std::optional<continuum::ModelKind> model_kind(const std::optional<std::string>& name) {
  if (!name) return std::nullopt;
  return continuum::model_kind_named(*name);
}

// ---- results ----

py::array_t<double> array(const std::vector<double>& v) { return py::array_t<double>(v.size(), v.data()); }

py::object matrix(const std::vector<std::vector<double>>& rows) {
  if (rows.empty()) return py::none();
  py::array_t<double> out({rows.size(), rows.front().size()});
  auto m = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[i].size() && j < rows.front().size(); ++j) m(i, j) = rows[i][j];
  return std::move(out);
}

Result to_python(const ResultFile& r) {
  Result out;
  out.path = r.path, out.engine = r.engine, out.state = r.state, out.scene_toml = r.scene_toml;
  for (const auto& [k, v] : r.summary) out.summary[py::str(k)] = v;
  for (const auto& [k, v] : r.text) out.summary[py::str(k)] = v;
  auto profiles = r.profiles;  // files written before every profile was listed keep the named ones
  for (const auto& [name, values] : {std::pair{"y", &r.y}, std::pair{"velocity_x", &r.velocity_x},
                                     std::pair{"shear_rate", &r.shear_rate}, std::pair{"porosity", &r.porosity}})
    if (!profiles.count(name) && !values->empty()) profiles[name] = *values;
  if (!profiles.count("velocity_x_err") && !r.velocity_x_err.empty()) profiles["velocity_x_err"] = r.velocity_x_err;
  for (const auto& [k, v] : profiles) out.profiles[py::str(k)] = array(v);
  for (const auto& [k, v] : r.series) out.series[py::str(k)] = array(v);
  out.snapshot_velocity = matrix(r.snapshot_velocity);
  out.snapshot_porosity = matrix(r.snapshot_porosity);
  return out;
}

py::object profile(const Result& r, const char* name) {
  return r.profiles.contains(name) ? py::object(r.profiles[name]) : py::object(py::none());
}

// ---- the commands ----

Result solve(const py::object& scene, const std::optional<std::string>& model, bool transient,
             const std::vector<std::string>& sets, const py::object& laws) {
  const Scene s = make_scene(scene, sets, laws);
  const auto kind = model_kind(model);
  ContinuumRun run;
  {
    py::gil_scoped_release release;
    run = run_continuum(s, kind, transient);
  }
  if (run.state == "failed") throw std::runtime_error("gouge.solve: " + run.profile.message);
  return to_python(continuum_result(to_toml(s), run));
}

py::dict sweep(const py::object& scene, const py::dict& grid, const std::optional<std::string>& model, int threads,
               const std::vector<std::string>& sets, const py::object& laws) {
  const auto [text, source] = scene_source(scene);
  const SceneTemplate plan(text, source);
  std::function<void(Scene&)> adjust;
  if (!laws.is_none()) {
    if (py::isinstance<Laws>(laws)) {
      const continuum::Laws given = laws.cast<const Laws&>().laws;
      adjust = [given](Scene& s) {
        s.laws = given;
        continuum::validate(s.model, s.laws);
      };
    } else {
      const std::string path = py::str(laws).cast<std::string>();
      adjust = [path](Scene& s) { apply_fit_file(s, path); };
    }
  }
  std::vector<SweepAxis> axes;
  py::dict values;
  for (const auto& [k, v] : grid) {
    SweepAxis axis{k.cast<std::string>(), {}};
    const py::sequence items = py::isinstance<py::array>(v) ? py::sequence(v.attr("tolist")()) : v.cast<py::sequence>();
    for (const py::handle item : items) axis.values.push_back(literal(item));
    values[k] = py::array(items);
    axes.push_back(std::move(axis));
  }
  const auto kind = model_kind(model);
  ContinuumSweep out;
  {
    py::gil_scoped_release release;
    out = sweep_continuum(plan, axes, kind, threads, sets, adjust);
  }
  std::vector<py::ssize_t> shape(out.shape.begin(), out.shape.end());
  py::dict result;
  auto put = [&](const char* name, const std::vector<double>& v) {
    py::array_t<double> a(v.size(), v.data());
    result[name] = a.reshape(shape);
  };
  put("friction", out.friction);
  put("inertial_number", out.inertial_number);
  put("wall_velocity", out.wall_velocity);
  put("porosity", out.porosity);
  put("thickness", out.thickness);
  put("band_fraction", out.band_fraction);
  put("cpu_seconds", out.cpu_seconds);
  py::module_ np = py::module_::import("numpy");
  result["state"] = np.attr("array")(out.state).attr("reshape")(py::tuple(py::cast(shape)));
  result["model"] = np.attr("array")(out.model).attr("reshape")(py::tuple(py::cast(shape)));
  result["axes"] = values;
  return result;
}

Result read(const std::string& path) {
  ResultFile r;
  {
    py::gil_scoped_release release;
    r = read_result(path);
  }
  return to_python(r);
}

Result dem(const py::object& scene, const std::string& output, int threads, bool resume, bool quiet,
           const py::object& progress, const std::vector<std::string>& sets, const std::string& cache_dir,
           const std::string& engine, int ranks) {
  const auto [text, source] = scene_source(scene);
  DemOptions o;
  o.scene_path = source;
  o.scene_text = text;
  o.overrides = sets;
  o.output = output;
  o.threads = threads;
  o.resume = resume;
  o.quiet = quiet;
  o.cache_dir = cache_dir;
  o.engine = engine;
  o.ranks = ranks;
  // The callback runs with the GIL; a Python exception in it (or Ctrl-C) stops the run, whose
  // last checkpoint stays, and is raised again once the GIL is back.
  std::shared_ptr<py::error_already_set> raised;
  o.on_sample = [&](double strain, double target, double friction) {
    py::gil_scoped_acquire acquire;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!progress.is_none()) progress(strain, target, friction);
    } catch (py::error_already_set& e) {
      raised = std::make_shared<py::error_already_set>(std::move(e));
      throw std::runtime_error("stopped from Python");
    }
  };
  int status = 0;
  try {
    py::gil_scoped_release release;
    status = run_dem(o);
  } catch (const std::runtime_error&) {
    if (!raised) throw;
  }
  if (raised) {
    raised->restore();
    throw py::error_already_set();
  }
  if (status == stopped_exit_status) {
    // Ctrl-C (or SIGTERM) while the run went on: it stopped cleanly with a checkpoint.
    PyErr_SetString(
        PyExc_KeyboardInterrupt,
        ("gouge.dem: stopped by a signal; checkpoint " + output + ".ckpt written, continue with resume=True").c_str());
    throw py::error_already_set();
  }
  if (status != 0) throw std::runtime_error("gouge.dem: the run failed (see the messages above); " + output);
  return read(output);
}

std::vector<std::vector<double>> rows_of(const py::object& m, const char* what) {
  if (m.is_none()) throw std::invalid_argument(std::string("gouge.localization: the result has no /snapshots/") + what);
  const auto a = m.cast<py::array_t<double, py::array::forcecast>>();
  const auto v = a.unchecked<2>();
  std::vector<std::vector<double>> out(v.shape(0), std::vector<double>(v.shape(1)));
  for (py::ssize_t i = 0; i < v.shape(0); ++i)
    for (py::ssize_t j = 0; j < v.shape(1); ++j) out[i][j] = v(i, j);
  return out;
}

/// coupling/analysis/localization.hpp on a DEM result's snapshots.
py::dict localization(const Result& r) {
  const auto velocity = rows_of(r.snapshot_velocity, "velocity_x");
  const auto porosity = rows_of(r.snapshot_porosity, "porosity");
  const auto y = r.profiles["y"].cast<std::vector<double>>();
  const double V = r.summary["wall_velocity"].cast<double>(), H = r.summary["thickness"].cast<double>();
  // From its file: the kept frames only, the scene's wall exclusion (as gouge dem and compare).
  const LocalizationReport loc =
      !r.path.empty() && std::filesystem::exists(r.path)
          ? io::result_localization(read_result(r.path))
          : analyse_localization(velocity, porosity, y, V, H, dem::default_wall_exclusion(H));
  py::dict out;
  out["index"] = array(loc.index);
  out["centre"] = array(loc.centre);
  out["null_threshold"] = loc.null_threshold;
  out["banded_index"] = banded_index;
  out["banded_fraction"] = loc.banded_fraction;
  out["centre_spread"] = loc.centre_spread;
  out["porosity_inside"] = loc.porosity_inside;
  out["porosity_outside"] = loc.porosity_outside;
  out["frames"] = loc.frames;
  return out;
}

Laws read_fit(const std::string& path) {
  Scene s;
  apply_fit_file(s, path);
  Laws out;
  out.laws = s.laws;
  out.source = path;
  const toml::table root = toml::parse_file(path);
  if (const auto* laws = root["laws"].as_table())
    for (const auto& [key, node] : *laws) {
      const std::string name(key.str());
      const auto* pair = node.as_array();
      if (name.size() > 5 && name.substr(name.size() - 5) == "_ci95" && pair && pair->size() == 2)
        out.ci95[name.substr(0, name.size() - 5)] = {pair->get(0)->value_or(0.0), pair->get(1)->value_or(0.0)};
    }
  return out;
}

template <class F>
py::object vectorised(F f, const py::object& x) {
  return py::vectorize(f)(py::array_t<double, py::array::forcecast>(x));
}

/// gouge.Laws: the paper's laws (Eqs. 5, 6, 8, 12) with a fit file's intervals.
void def_laws_class(py::module_& m) {
  py::class_<Laws>(m, "Laws", "The laws of the paper: Eq. 5 (mu_*), Eq. 6 (c_N), Eq. 8 (phi_*), Eq. 12")
      .def(py::init([](double mu_qs, double mu_a, double mu_b, double phi_qs, double phi_a, double phi_b, double c_N,
                       double sbc_exponent, double critical_porosity_excess) {
             Laws l;
             l.laws.friction = {mu_qs, mu_a, mu_b};
             l.laws.dilatancy = {phi_qs, phi_a, phi_b};
             l.laws.c_N = c_N, l.laws.sbc_exponent = sbc_exponent;
             l.laws.critical_porosity_excess = critical_porosity_excess;
             l.source = "given";
             continuum::validate(continuum::ModelSpec{}, l.laws);
             return l;
           }),
           py::kw_only(), py::arg("mu_qs") = 0.258, py::arg("mu_a") = 0.85, py::arg("mu_b") = 0.81,
           py::arg("phi_qs") = 0.1858, py::arg("phi_a") = 0.224, py::arg("phi_b") = 0.85, py::arg("c_N") = 0.17,
           py::arg("sbc_exponent") = 0.3, py::arg("critical_porosity_excess") = 3.2e-3)
      .def_property_readonly("mu_qs", [](const Laws& l) { return l.laws.friction.mu_qs; })
      .def_property_readonly("mu_a", [](const Laws& l) { return l.laws.friction.a; })
      .def_property_readonly("mu_b", [](const Laws& l) { return l.laws.friction.b; })
      .def_property_readonly("phi_qs", [](const Laws& l) { return l.laws.dilatancy.phi_qs; })
      .def_property_readonly("phi_a", [](const Laws& l) { return l.laws.dilatancy.a; })
      .def_property_readonly("phi_b", [](const Laws& l) { return l.laws.dilatancy.b; })
      .def_property_readonly("c_N", [](const Laws& l) { return l.laws.c_N; })
      .def_property_readonly("sbc_exponent", [](const Laws& l) { return l.laws.sbc_exponent; })
      .def_property_readonly("critical_porosity_excess", [](const Laws& l) { return l.laws.critical_porosity_excess; })
      .def_readonly("ci95", &Laws::ci95, "95% intervals of a fit file's parameters (empty otherwise)")
      .def_readonly("source", &Laws::source)
      .def("__repr__", [](const Laws& l) {
        std::ostringstream s;
        s << "gouge.Laws(mu_qs=" << l.laws.friction.mu_qs << ", mu_a=" << l.laws.friction.a
          << ", mu_b=" << l.laws.friction.b << ", phi_qs=" << l.laws.dilatancy.phi_qs
          << ", phi_a=" << l.laws.dilatancy.a << ", phi_b=" << l.laws.dilatancy.b << ", c_N=" << l.laws.c_N
          << ", critical_porosity_excess=" << l.laws.critical_porosity_excess << ")  # " << l.source;
        return s.str();
      });
}

/// gouge.Result: a result file's summary, profiles and series.
void def_result_class(py::module_& m) {
  py::class_<Result>(m, "Result", "A result: summary attributes, profiles and series as numpy arrays")
      .def_readonly("path", &Result::path)
      .def_readonly("engine", &Result::engine)
      .def_readonly("state", &Result::state)
      .def_readonly("scene", &Result::scene_toml, "the full effective scene (TOML)")
      .def_readonly("summary", &Result::summary)
      .def_readonly("profiles", &Result::profiles)
      .def_readonly("series", &Result::series)
      .def_readonly("snapshot_velocity", &Result::snapshot_velocity)
      .def_readonly("snapshot_porosity", &Result::snapshot_porosity)
      .def_property_readonly("y", [](const Result& r) { return profile(r, "y"); })
      .def_property_readonly("velocity_x", [](const Result& r) { return profile(r, "velocity_x"); })
      .def_property_readonly("shear_rate", [](const Result& r) { return profile(r, "shear_rate"); })
      .def_property_readonly(
          "porosity", [](const Result& r) { return profile(r, "porosity"); },
          "the porosity profile (the summary's global porosity: summary['porosity'])")
      .def_property_readonly("fluidity", [](const Result& r) { return profile(r, "fluidity"); })
      .def("__getattr__",
           [](const Result& r, const std::string& name) -> py::object {
             if (r.summary.contains(name)) return r.summary[py::str(name)];
             throw py::attribute_error("gouge.Result has no attribute or /summary entry '" + name + "'");
           })
      .def("__repr__", [](const Result& r) {
        return "<gouge.Result " + r.engine + " " + r.state + (r.path.empty() ? "" : " " + r.path) + ">";
      });
}

/// The verbs: solve, sweep, read, localization, read_fit, dem.
void def_verbs(py::module_& m) {
  m.def("solve", &gouge::python::solve, py::arg("scene"), py::kw_only(), py::arg("model") = py::none(),
        py::arg("transient") = false, py::arg("set") = std::vector<std::string>{}, py::arg("laws") = py::none(),
        "Continuum solve of a scene (dict or TOML path), as `gouge solve`; returns a Result. "
        "model: local, ngf, localizing or auto (default: the scene's); laws: a Laws or a fit file.");
  m.def("sweep", &gouge::python::sweep, py::arg("scene"), py::arg("grid"), py::kw_only(), py::arg("model") = py::none(),
        py::arg("threads") = 0, py::arg("set") = std::vector<std::string>{}, py::arg("laws") = py::none(),
        "Steady solves over the outer product of grid {key: values}; arrays shaped by the grid "
        "(first key slowest). threads = 0: all cores.");
  m.def("read", &gouge::python::read, py::arg("path"),
        "Any gouge result file (DEM, continuum, LAMMPS engine) as a Result");
  m.def("localization", &gouge::python::localization, py::arg("result"),
        "Localization of a DEM result from its snapshots (coupling/analysis/localization.hpp): per-frame index "
        "(narrowest window holding 80% of the velocity jump, share of H) and centre, banded_fraction, "
        "centre_spread, porosity inside / outside the fast zones");
  m.def("read_fit", &gouge::python::read_fit, py::arg("path"),
        "The laws of a `gouge fit` file, with their 95% intervals");
  m.def("dem", &gouge::python::dem, py::arg("scene"), py::kw_only(), py::arg("output") = "dem.h5",
        py::arg("threads") = 1, py::arg("resume") = false, py::arg("quiet") = true, py::arg("progress") = py::none(),
        py::arg("set") = std::vector<std::string>{}, py::arg("cache_dir") = "", py::arg("engine") = "gouge",
        py::arg("ranks") = 1,
        "A DEM run in-process (as `gouge dem`), for small layers; progress(strain, target, friction) is "
        "called at every sample and may raise to stop. engine='lammps' runs it with LAMMPS (on `ranks` MPI "
        "ranks; progress then follows the converted frames). Returns the Result read from `output`.");
}

/// gouge.laws: the paper's laws as vectorised functions of numpy arrays.
void def_laws_module(py::module_ laws) {
  const Laws defaults;
  laws.def(
      "friction",
      [](const py::object& I, const Laws& l) {
        return vectorised([&](double i) { return continuum::friction(l.laws.friction, i); }, I);
      },
      py::arg("inertial_number"), py::arg("laws") = defaults, "Eq. 5: mu(I) = mu_qs + a_mu I^b_mu");
  laws.def(
      "inertial_number",
      [](const py::object& mu, const Laws& l) {
        return vectorised([&](double x) { return continuum::inertial_number_for(l.laws.friction, x); }, mu);
      },
      py::arg("friction"), py::arg("laws") = defaults, "Eq. 5 inverted (0 at or below mu_qs)");
  laws.def(
      "sbc_inertial_number",
      [](const py::object& mu, const py::object& N, const Laws& l) {
        return py::vectorize([&](double x, double n) { return continuum::sbc_inertial_number(l.laws, x, n); })(
            py::array_t<double, py::array::forcecast>(mu), py::array_t<double, py::array::forcecast>(N));
      },
      py::arg("friction"), py::arg("normal_stress"), py::arg("laws") = defaults,
      "Eq. 6: I = mu^-1(mu) [1 + c_N N^0.3 / (mu - mu_qs)] (0 at or below mu_qs)");
  laws.def(
      "porosity",
      [](const py::object& I, const Laws& l) {
        return vectorised([&](double i) { return continuum::porosity(l.laws.dilatancy, i); }, I);
      },
      py::arg("inertial_number"), py::arg("laws") = defaults, "Eq. 8: phi(I) = phi_qs + a_phi I^b_phi");
  laws.def(
      "inertial_number_for_porosity",
      [](const py::object& phi, const Laws& l) {
        return vectorised([&](double x) { return continuum::inertial_number_for_porosity(l.laws.dilatancy, x); }, phi);
      },
      py::arg("porosity"), py::arg("laws") = defaults, "Eq. 8 inverted (0 at or below phi_qs)");
  laws.def(
      "critical_porosity", [](const Laws& l) { return l.laws.dilatancy.phi_qs + l.laws.critical_porosity_excess; },
      py::arg("laws") = defaults, "Eq. 12: phi_c = phi_qs + (phi_c - phi_qs)");
  laws.def(
      "critical_inertial_number", [](const Laws& l) { return continuum::critical_inertial_number(l.laws); },
      py::arg("laws") = defaults, "Eq. 11: I_c = phi^-1(phi_c)");
  laws.def(
      "local_fluidity",
      [](const py::object& mu, const py::object& P, const Laws& l, const std::string& local_law) {
        continuum::ModelSpec spec;
        if (local_law == "eq6")
          spec.local_law = continuum::LocalRheology::eq6;
        else if (local_law != "eq5")
          throw std::invalid_argument("local_law = \"" + local_law + "\": allowed eq5, eq6");
        const continuum::LocalLaw law = continuum::local_law(l.laws, spec);
        return py::vectorize([&](double x, double p) { return continuum::local_fluidity(law, x, p); })(
            py::array_t<double, py::array::forcecast>(mu), py::array_t<double, py::array::forcecast>(P));
      },
      py::arg("friction"), py::arg("pressure"), py::arg("laws") = defaults, py::arg("local_law") = "eq5",
      "g_loc(mu, P) = sqrt(P/rho) I(mu) / mu, I from Eq. 5 (or Eq. 6); 0 at or below mu_qs");
  laws.def(
      "well_posedness",
      [](const py::object& I, const Laws& l) {
        return vectorised([&](double i) { return continuum::well_posedness(l.laws.friction, i); }, I);
      },
      py::arg("inertial_number"), py::arg("laws") = defaults,
      "Barker-Gray C(I) of incompressible mu(I): ill-posed where C > 0");
}

}  // namespace

}  // namespace gouge::python

PYBIND11_MODULE(gouge, m) {
  using namespace gouge::python;
  m.doc() = "gouge: planar shear of granular layers (DEM, continuum, the paper's laws) from Python";
  def_laws_class(m);
  def_result_class(m);
  def_verbs(m);
  def_laws_module(m.def_submodule("laws", "The paper's laws as vectorised functions of numpy arrays"));
}
