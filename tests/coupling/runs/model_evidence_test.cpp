// `--model auto` by evidence: the cheapest model within the accuracy, the most accurate when
// none is, no choice outside the measured range; and a scene's auto choice reads the committed
// table (data/model_accuracy.toml) where the scene lies inside it.
#include "coupling/runs/model_evidence.hpp"

#include <gtest/gtest.h>

#include "coupling/io/scene_file.hpp"
#include "coupling/runs/continuum_run.hpp"

namespace gouge {
namespace {

std::vector<ModelEvidence> table() {
  // One regime, H 90..110 and I 0.04..0.08; errors 1.4% (local), 1.5%, 1.1%, 1.6%.
  std::vector<ModelEvidence> t;
  const std::pair<const char*, double> entries[] = {
      {"localizing", 0.016}, {"ngf_fitted", 0.011}, {"local", 0.014}, {"ngf_default", 0.015}};
  for (auto [model, error] : entries) t.push_back({"rbc_fast", model, error, 0.01, 20, 10, 90, 110, 0.04, 0.08});
  return t;
}

TEST(ModelEvidence, CheapestWithinTheAccuracyElseTheMostAccurate) {
  const auto loose = choose_by_evidence(table(), true, 0.05, 100, 0.02, 1.0);
  ASSERT_TRUE(loose);
  EXPECT_EQ(loose->model, "local");  // the cheapest, 1.4% <= 2%
  EXPECT_TRUE(loose->meets);
  EXPECT_NE(loose->reason.find("ngf_fitted 1.1%"), std::string::npos) << loose->reason;
  const auto tight = choose_by_evidence(table(), true, 0.05, 100, 0.012, 1.0);
  ASSERT_TRUE(tight);
  EXPECT_EQ(tight->model, "ngf_fitted");  // the only one within 1.2%
  const auto none = choose_by_evidence(table(), true, 0.05, 100, 0.005, 1.0);
  ASSERT_TRUE(none);
  EXPECT_EQ(none->model, "ngf_fitted");  // the most accurate, said so
  EXPECT_FALSE(none->meets);
  EXPECT_NE(none->reason.find("none within both"), std::string::npos) << none->reason;
}

TEST(ModelEvidence, TheProfileTargetRulesOutACheaperModel) {
  // Profile RMS: local 0.03, ngf_default 0.025, ngf_fitted 0.008 (all within 2% in mu): with a
  // 0.01 profile target only the fitted NGF qualifies.
  std::vector<ModelEvidence> t = table();
  for (ModelEvidence& e : t) e.profile_rms = e.model == "local" ? 0.03 : e.model == "ngf_fitted" ? 0.008 : 0.025;
  const auto c = choose_by_evidence(t, true, 0.05, 100, 0.02, 0.01);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->model, "ngf_fitted");
  EXPECT_TRUE(c->meets);
  EXPECT_EQ(choose_by_evidence(t, true, 0.05, 100, 0.02, 0.05)->model, "local");
}

TEST(ModelEvidence, NoChoiceOutsideTheMeasuredRange) {
  EXPECT_FALSE(choose_by_evidence(table(), true, 0.05, 200, 0.02, 1.0));   // thicker than measured
  EXPECT_FALSE(choose_by_evidence(table(), true, 0.1, 100, 0.02, 1.0));    // faster than measured
  EXPECT_FALSE(choose_by_evidence(table(), true, 0.01, 100, 0.02, 1.0));   // another regime
  EXPECT_FALSE(choose_by_evidence(table(), false, 0.05, 100, 0.02, 1.0));  // SBC: no entry
}

TEST(ModelEvidence, TheMeasuredRangeDecidesNotTheRegimeSplit) {
  // rbc_fast's runs reached I = 0.0297 (a nominal 0.03 run, measured on its dilated layer): a
  // scene at 0.0298, below the 0.03 that names the regimes, gets rbc_fast's evidence; at 0.0296
  // none holds it. A regime whose range also holds it and whose name fits wins.
  std::vector<ModelEvidence> t = table();
  for (ModelEvidence& e : t) e.inertial_min = 0.0297;
  const auto c = choose_by_evidence(t, true, 0.0298, 100, 0.02, 1.0);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->model, "local");
  EXPECT_NE(c->reason.find("rbc_fast"), std::string::npos) << c->reason;
  EXPECT_FALSE(choose_by_evidence(t, true, 0.0296, 100, 0.02, 1.0));
  for (auto [model, error] : {std::pair<const char*, double>{"local", 0.03}, {"ngf_fitted", 0.012}})
    t.push_back({"rbc_slow", model, error, 0.01, 20, 10, 90, 110, 0.001, 0.0299});
  const auto slow = choose_by_evidence(t, true, 0.0298, 100, 0.02, 1.0);
  ASSERT_TRUE(slow);
  EXPECT_EQ(slow->model, "ngf_fitted");  // rbc_slow's evidence: local 3% misses 2%
  EXPECT_NE(slow->reason.find("rbc_slow"), std::string::npos) << slow->reason;
}

TEST(ModelEvidence, AutoReadsTheCommittedTableInsideItsRange) {
  const std::vector<ModelEvidence> committed = load_model_evidence(GOUGE_SOURCE_DIR "/data/model_accuracy.toml");
  ASSERT_FALSE(committed.empty());
  // RBC at H = 96, I = 0.05, N = 1e-4: inside the campaign's range.
  const Scene inside = parse_scene(
      "[layer]\nthickness = 96\n[loading]\nnormal_stress = 1e-4\ninertial_number = 0.05\n[model]\nkind = \"auto\"\n");
  const ContinuumRun a = run_continuum(inside, std::nullopt, false);
  EXPECT_NE(a.reason.find("cross-validated mu error and profile"), std::string::npos) << a.reason;
  EXPECT_EQ(a.state, "steady");
  // H = 300: outside it, the rule-based choice, saying why.
  const Scene outside = parse_scene(
      "[layer]\nthickness = 300\n[loading]\nnormal_stress = 1e-4\ninertial_number = 0.05\n[model]\nkind = \"auto\"\n");
  const ContinuumRun b = run_continuum(outside, std::nullopt, false);
  EXPECT_NE(b.reason.find("no cross-validated evidence"), std::string::npos) << b.reason;
}

TEST(ModelEvidence, AMalformedTableIsRefusedNamingTheEntry) {
  const std::string path = ::testing::TempDir() + "/bad_accuracy.toml";
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("[sbc.local]\nquantity_error = 0.1\n", f);
  std::fclose(f);
  try {
    load_model_evidence(path);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("[sbc.local]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gouge
