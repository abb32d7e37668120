#include "coupling/runs/model_evidence.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace gouge {

namespace {

/// Cost rank of a model (lower is cheaper): local mu(I) is algebraic, NGF one steady solve
/// (default or fitted parameters alike), the localizing model a henann_kamrin solve.
int cost_rank(const std::string& model) {
  if (model == "local") return 0;
  if (model == "ngf_default") return 1;
  if (model == "ngf_fitted") return 2;
  return 3;
}

double number(const toml::table& t, const std::string& where, const char* key) {
  const auto v = t[key].value<double>();
  if (!v) throw std::invalid_argument(where + ": no number " + key);
  return *v;
}

}  // namespace

std::vector<ModelEvidence> load_model_evidence(const std::string& path) {
  std::vector<ModelEvidence> out;
  if (!std::filesystem::exists(path)) return out;
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(path + ": not a readable accuracy table (" + std::string(e.description()) + ")");
  }
  for (const auto& [regime, models] : root) {
    const toml::table* per_model = models.as_table();
    if (!per_model) continue;
    for (const auto& [model, entry] : *per_model) {
      const toml::table* t = entry.as_table();
      const std::string where = path + " [" + std::string(regime.str()) + "." + std::string(model.str()) + "]";
      if (!t) throw std::invalid_argument(where + ": not a table");
      ModelEvidence e;
      e.regime = std::string(regime.str());
      e.model = std::string(model.str());
      e.quantity_error = number(*t, where, "quantity_error");
      e.profile_rms = number(*t, where, "profile_rms");
      e.predictions = static_cast<int>(number(*t, where, "predictions"));
      e.runs = static_cast<int>(number(*t, where, "runs"));
      const toml::array* h = (*t)["thickness"].as_array();
      const toml::array* i = (*t)["inertial_number"].as_array();
      if (!h || !i || h->size() != 2 || i->size() != 2)
        throw std::invalid_argument(where + ": thickness and inertial_number must be [min, max]");
      e.thickness_min = h->get(0)->value<double>().value_or(0.0);
      e.thickness_max = h->get(1)->value<double>().value_or(0.0);
      e.inertial_min = i->get(0)->value<double>().value_or(0.0);
      e.inertial_max = i->get(1)->value<double>().value_or(0.0);
      out.push_back(e);
    }
  }
  return out;
}

std::string evidence_regime(bool rate_controlled, double inertial_number) {
  if (!rate_controlled) return "sbc";
  return inertial_number < 0.03 ? "rbc_slow" : "rbc_fast";
}

std::optional<EvidenceChoice> choose_by_evidence(const std::vector<ModelEvidence>& table, bool rate_controlled,
                                                 double inertial_number, double thickness, double accuracy,
                                                 double profile_accuracy) {
  // Entries of the scene's loading (RBC: rbc_slow or rbc_fast; SBC: sbc) whose measured range
  // holds it. The ranges are where the evidence is, so they decide: a scene at I = 0.0298 lies in
  // rbc_fast's range when that regime's runs reached it, though 0.03 splits the regimes' names.
  // Where ranges of two regimes hold it, the regime its I names is taken.
  const std::string named = evidence_regime(rate_controlled, inertial_number);
  std::vector<const ModelEvidence*> usable;
  for (const ModelEvidence& e : table)
    if ((e.regime == "sbc") == !rate_controlled && e.predictions > 0 && thickness >= e.thickness_min &&
        thickness <= e.thickness_max && inertial_number >= e.inertial_min && inertial_number <= e.inertial_max)
      usable.push_back(&e);
  if (usable.empty()) return std::nullopt;
  const bool named_holds =
      std::any_of(usable.begin(), usable.end(), [&](const ModelEvidence* e) { return e->regime == named; });
  const std::string regime = named_holds ? named : usable.front()->regime;
  usable.erase(
      std::remove_if(usable.begin(), usable.end(), [&](const ModelEvidence* e) { return e->regime != regime; }),
      usable.end());
  std::sort(usable.begin(), usable.end(),
            [](const ModelEvidence* a, const ModelEvidence* b) { return cost_rank(a->model) < cost_rank(b->model); });
  EvidenceChoice c;
  const ModelEvidence* pick = nullptr;
  for (const ModelEvidence* e : usable)
    if (e->quantity_error <= accuracy && e->profile_rms <= profile_accuracy) {
      pick = e;
      c.meets = true;
      break;
    }
  // None meets both: the one whose worse miss, relative to its target, is smallest.
  const auto miss = [&](const ModelEvidence* e) {
    return std::max(e->quantity_error / accuracy, e->profile_rms / profile_accuracy);
  };
  if (!pick)
    pick = *std::min_element(usable.begin(), usable.end(),
                             [&](const ModelEvidence* a, const ModelEvidence* b) { return miss(a) < miss(b); });
  c.model = pick->model;
  const char* quantity = rate_controlled ? "mu" : "I";
  std::string evidence;
  for (const ModelEvidence* e : usable) {
    char item[200];
    std::snprintf(item, sizeof item, "%s%s %.2g%%, profile %.3g (%d predictions of %d runs)",
                  evidence.empty() ? "" : ", ", e->model.c_str(), 100 * e->quantity_error, e->profile_rms,
                  e->predictions, e->runs);
    evidence += item;
  }
  char text[1024];
  std::snprintf(text, sizeof text,
                "cross-validated %s error and profile RMS(v/V) in %s (H %g..%g, I %.3g..%.3g; "
                "data/model_accuracy.toml): %s; targets %.2g%% and %.3g: %s: %s",
                quantity, regime.c_str(), pick->thickness_min, pick->thickness_max, pick->inertial_min,
                pick->inertial_max, evidence.c_str(), 100 * accuracy, profile_accuracy,
                c.meets ? "the cheapest within both" : "none within both, the nearest", pick->model.c_str());
  c.reason = text;
  return c;
}

}  // namespace gouge
