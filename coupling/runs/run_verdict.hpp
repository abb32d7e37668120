#pragma once
// The verdict on a DEM run as /summary stores it (dem/run_summary.hpp: state, reason, errors
// with their independent samples, the drift test of each headline quantity), and judging a
// stored result again from its /series without rerunning it (`gouge judge`).
//
// A result judged again keeps its profiles (they were averaged over the blocks after the cut
// of the rule that wrote them: /summary profiles_transient_strain says where); its series
// numbers, state, band analysis and momentum-balance flag are recomputed.
#include <string>

#include "coupling/analysis/localization.hpp"
#include "coupling/io/hdf5_io.hpp"
#include "dem/run_summary.hpp"

namespace gouge::io {

/// The rule that judged a run, as stored in /summary verdict.
std::string verdict_rule(const dem::SteadyCriteria& criteria);

void write_series_verdict(hid_t summary_group, const dem::SeriesSummary& summary);
void write_localization_attributes(hid_t summary_group, const LocalizationReport& localization);

struct Rejudged {
  std::string path, old_state, new_state, reason;
};

/// Judge the DEM result at `path` again by the current rule and rewrite its /summary in place
/// (atomically: a copy is updated and renamed over it).
Rejudged rejudge_result(const std::string& path);

}  // namespace gouge::io
