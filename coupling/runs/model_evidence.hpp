#pragma once
// `--model auto` by evidence: data/model_accuracy.toml (scripts/cross_validate.py) holds, per
// regime (rbc_slow: RBC at I < 0.03, rbc_fast: RBC at I >= 0.03, sbc) and model (local, ngf_default, ngf_fitted,
// localizing), the median cross-validated error of mu (RBC) or I (SBC) over DEM runs the model
// did not see, and their profile RMS(v/V), with the thickness and nominal I range those runs
// span. A scene inside an entry's range gets the cheapest model within model.auto_accuracy and
// model.auto_profile_accuracy; where none is, the one nearest its targets, saying so; outside every range, no evidence
// (the rule-based choice of continuum/model_choice.hpp stands, and says why).
#include <optional>
#include <string>
#include <vector>

#include "continuum/model_spec.hpp"

namespace gouge {

struct ModelEvidence {
  std::string regime, model;  ///< model: local, ngf_default, ngf_fitted, localizing
  double quantity_error = 0, profile_rms = 0;
  int predictions = 0, runs = 0;
  double thickness_min = 0, thickness_max = 0, inertial_min = 0, inertial_max = 0;
};

/// The table in `path`; empty when the file is absent. Throws std::invalid_argument naming the
/// file and the entry for a malformed one.
std::vector<ModelEvidence> load_model_evidence(const std::string& path);

/// The regime name of a scene: rbc_slow, rbc_fast or sbc.
std::string evidence_regime(bool rate_controlled, double inertial_number);

struct EvidenceChoice {
  std::string model;   ///< one of the table's model names
  bool meets = false;  ///< its error is within the accuracy
  std::string reason;  ///< the evidence used, for the result's model_reason
};

/// The choice for a scene (RBC or SBC, I, thickness H), or none when no entry of its loading
/// holds the scene in its measured range (the regime its I names first, where two do): the
/// cheapest model within both `accuracy` (mu or I, relative) and `profile_accuracy` (RMS of
/// v/V); where none is, the one nearest its targets.
std::optional<EvidenceChoice> choose_by_evidence(const std::vector<ModelEvidence>& table, bool rate_controlled,
                                                 double inertial_number, double thickness, double accuracy,
                                                 double profile_accuracy);

}  // namespace gouge
