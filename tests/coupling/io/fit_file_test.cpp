// The fit file: what `gouge fit` writes is what `--laws` applies, and nothing the model refuses.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "coupling/cli/fit_command.hpp"
#include "coupling/io/scene_file.hpp"
#include "temp_dir.hpp"

namespace gouge {
namespace {

std::string write_temp(const std::string& text, const std::string& name) {
  const std::string path = testing::temp_file(name);
  std::ofstream(path) << text;
  return path;
}

FitReport report_with_tails(double alpha) {
  FitReport r;
  r.runs = 5;
  r.tails.status = fit::FitStatus::converged;
  r.tails.alpha = alpha;
  r.tails.alpha_err = 0.03;
  r.tails.prefactor = 1.37;
  r.tails.resolved = true;  // the exponent's range check is the fit file's own
  r.tail_count = 22;
  r.wall_fluidity_ratio = 1.99;
  r.band.runs_below = 2;
  r.band.excess = 4.5e-3;
  r.band.excess_err = 9e-4;
  return r;
}

TEST(FitFile, TailsAndBandPorosityReachTheModelThroughLaws) {
  const std::string path = write_temp(fit_file_text(report_with_tails(0.43)), "gouge_fit_file_test.toml");
  Scene scene = parse_scene("");
  apply_fit_file(scene, path);
  EXPECT_DOUBLE_EQ(scene.model.nonlocal_amplitude, 1.37);
  EXPECT_DOUBLE_EQ(scene.model.nonlocal_exponent, 0.43);
  ASSERT_TRUE(scene.model.bottom.fluidity_ratio && scene.model.top.fluidity_ratio);
  EXPECT_DOUBLE_EQ(*scene.model.bottom.fluidity_ratio, 1.99);
  EXPECT_DOUBLE_EQ(*scene.model.top.fluidity_ratio, 1.99);
  EXPECT_DOUBLE_EQ(scene.laws.critical_porosity_excess, 4.5e-3);
  // Laws the fit did not converge on keep the scene's (the paper's) values.
  EXPECT_DOUBLE_EQ(scene.laws.friction.mu_qs, 0.258);
  std::filesystem::remove(path);
}

TEST(FitFile, ListsEveryFittedTail) {
  // One entry per tail (a run's bottom, then top), resolved or not: what a figure of the decay
  // length against mu - mu_qs plots. Values that print exactly.
  FitReport r = report_with_tails(0.43);
  r.tail_count = 2;
  r.tail_friction = {0.3, 0.3};
  r.tail_length = {6.25, 8.5};
  r.tail_length_err = {1.5, 4.25};
  r.tail_resolved = {true, false};
  const std::string text = fit_file_text(r);
  EXPECT_NE(text.find("tail_friction = [0.3, 0.3]\n"), std::string::npos) << text;
  EXPECT_NE(text.find("tail_length = [6.25, 8.5]\n"), std::string::npos) << text;
  EXPECT_NE(text.find("tail_length_err = [1.5, 4.25]\n"), std::string::npos) << text;
  EXPECT_NE(text.find("tail_resolved = [true, false]\n"), std::string::npos) << text;
  // The file still reads as a fit file (two tails give no [model]: it needs three).
  const std::string path = write_temp(text, "gouge_fit_file_test_tails.toml");
  Scene scene = parse_scene("");
  EXPECT_NO_THROW(apply_fit_file(scene, path));
  std::filesystem::remove(path);
}

TEST(FitFile, AnUnresolvedExponentFallsBackToKamrinKovalsAmplitude) {
  // alpha <= 0 (no mu dependence) is outside the model's (0, 2] and not resolved: the file
  // carries A at alpha = 1/2 instead, and the wall ratio.
  FitReport r = report_with_tails(-0.01);
  r.tails_at_kk.status = fit::FitStatus::converged;
  r.tails_at_kk.prefactor = 2.5;
  const std::string path = write_temp(fit_file_text(r), "gouge_fit_file_test2.toml");
  Scene scene = parse_scene("[model]\nnonlocal_exponent = 0.4\n");
  apply_fit_file(scene, path);
  EXPECT_DOUBLE_EQ(scene.model.nonlocal_amplitude, 2.5);
  EXPECT_DOUBLE_EQ(scene.model.nonlocal_exponent, 0.5);
  EXPECT_DOUBLE_EQ(*scene.model.top.fluidity_ratio, 1.99);
  // Without any amplitude estimate only the wall ratio is written.
  r.tails_at_kk.status = fit::FitStatus::too_few_points;
  const std::string text = fit_file_text(r);
  EXPECT_EQ(text.find("nonlocal_"), std::string::npos) << text;
  EXPECT_NE(text.find("wall_fluidity_ratio = 1.99"), std::string::npos) << text;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace gouge
