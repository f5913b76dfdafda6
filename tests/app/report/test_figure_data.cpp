// The CSV file behind each figure of run and paper holds the numbers the results files hold:
// tracks_data.csv against steps.csv (and the typed trial, to the bit), the data of Figs 8-9 against
// summary.json's per-condition mean and std and the paper's values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "app/infra/errors.hpp"
#include "app/infra/format.hpp"
#include "app/infra/staged_output.hpp"
#include "app/report/figures.hpp"
#include "app/report/paper_report.hpp"
#include "app/report/report.hpp"
#include "app/scenario/paper_conditions.hpp"
#include "app/scenario/scenario.hpp"
#include "support_cli.hpp"
#include "support_csv.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // ScratchDir, read_text, read_csv, csv_number, kPaperScene
namespace fs = std::filesystem;

// A trial of `steps` steps seen by two cameras, numbers with every digit a double has: the second
// camera saw nothing at step 2 (a missing step) and the first has no model pixel at step 0.
TrialResult synthetic_trial(int index, int steps, double seed) {
  TrialResult t;
  t.trial = index;
  t.seed = static_cast<std::uint64_t>(1000 + index);
  t.status = controller::LoopStatus::kPlaced;
  t.placement = Placement{0.5 + seed / 7.0, 0.8 + seed / 9.0, {}, Eigen::Vector3d(1, 2, 3), {}};
  for (const char* name : {"cam_a", "cam_b"}) {
    TrialCamera c;
    c.name = name;
    c.fit_status = vision::FitStatus::kConverged;
    c.fit_rms_px = 0.1 + seed / 3.0;
    t.cameras.push_back(c);
  }
  t.cameras[1].missing_steps = {2};
  for (int s = 0; s < steps; ++s) {
    TrialStep step;
    step.step = s;
    step.F_mm = Eigen::Vector3d(400.0 + s / 3.0, -200.0 + s / 7.0, 100.0);
    for (int c = 0; c < 2; ++c) {
      StepCamera cam;
      const double u = 300.0 + seed + 10.0 * s / 3.0 + c / 11.0, v = 240.0 - s / 13.0 + c;
      if (!(c == 1 && s == 2)) cam.detected_px = Eigen::Vector2d(u, v);
      cam.truth_px = Eigen::Vector2d(u + 0.01, v - 0.01);
      cam.truth_visible = true;
      if (!(c == 0 && s == 0)) cam.model_px = Eigen::Vector2d(u + 0.1 / 3.0, v - 0.2 / 7.0);
      step.cameras.push_back(cam);
    }
    t.steps.push_back(step);
  }
  return t;
}

bool same_or_both_missing(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

TEST(FigureData, TracksHoldTheFirstTrialsPixelsAsStepsCsvDoes) {
  const ScratchDir dir("tracks-data");
  Scenario scenario = load_scenario(kPaperScene);
  scenario.name = "a name, with \"quotes\"";  // the CSV quotes it
  const std::vector<TrialResult> trials{synthetic_trial(0, 5, 0.25), synthetic_trial(1, 5, 0.5)};
  StagedOutput out(dir.path(), "run");
  const std::vector<std::string> figure_data = write_run_outputs(out, "", scenario, trials);
  out.commit();
  ASSERT_EQ(figure_data, std::vector<std::string>{"tracks_data.csv"});

  const auto tracks = read_csv(dir / "tracks_data.csv");
  const auto steps = read_csv(dir / "steps.csv");
  ASSERT_EQ(tracks.size(), 5u * 2u);  // trial 0 only: one row per step and camera
  for (const CsvRow& row : tracks) {
    EXPECT_EQ(row.at("scenario"), scenario.name);
    EXPECT_EQ(row.at("trial"), "0");
    const int s = std::stoi(row.at("step"));
    const int c = row.at("camera") == "cam_a" ? 0 : 1;
    // The same row of steps.csv, which holds 10 significant digits.
    const CsvRow* same = nullptr;
    for (const CsvRow& r : steps)
      if (r.at("trial") == "0" && r.at("step") == row.at("step") &&
          r.at("camera") == row.at("camera"))
        same = &r;
    ASSERT_NE(same, nullptr) << "step " << s << " " << row.at("camera");
    for (const char* axis : {"x", "y"}) {
      // One name for one quantity: the detected pixel is detected_*_px in both files.
      const double measured = csv_number(row.at(std::string("detected_") + axis + "_px"));
      const double model = csv_number(row.at(std::string("model_") + axis + "_px"));
      const double detected = csv_number(same->at(std::string("detected_") + axis + "_px"));
      const double model_steps = csv_number(same->at(std::string("model_") + axis + "_px"));
      EXPECT_EQ(std::isnan(measured), std::isnan(detected));
      EXPECT_EQ(std::isnan(model), std::isnan(model_steps));
      if (!std::isnan(measured)) {
        EXPECT_NEAR(measured, detected, 1e-9 * std::abs(detected));
      }
      if (!std::isnan(model)) {
        EXPECT_NEAR(model, model_steps, 1e-9 * std::abs(model_steps));
      }
      // Measured minus model, empty unless both exist.
      EXPECT_TRUE(same_or_both_missing(csv_number(row.at(std::string("residual_") + axis + "_px")),
                                       measured - model));
    }
    // To the bit, against the typed trial.
    const StepCamera& cam = trials[0].steps[s].cameras[c];
    if (cam.detected_px) {
      EXPECT_EQ(csv_number(row.at("detected_x_px")), cam.detected_px->x());
    }
    if (cam.model_px) {
      EXPECT_EQ(csv_number(row.at("model_y_px")), cam.model_px->y());
    }
    EXPECT_EQ(row.at("vision_data"), c == 1 && s == 2 ? "0" : "1");
  }
}

TEST(FigureData, Figs8And9HoldSummaryJsonsMeanAndStdAndThePapersValues) {
  const ScratchDir dir("paper-data");
  const Scenario base = load_scenario(kPaperScene);
  const std::vector<PaperCondition> conditions = paper_conditions(base);
  constexpr int kTrials = 3;
  std::vector<TrialResult> results;
  for (std::size_t c = 0; c < conditions.size(); ++c)
    for (int t = 0; t < kTrials; ++t)
      results.push_back(synthetic_trial(t, 3, static_cast<double>(c) / 3.0 + t / 17.0));
  results[4].placement.reset();  // one trial of A_type_1 did not place
  StagedOutput out(dir.path(), "run");
  const PaperReport report = write_paper_outputs(out, base, conditions, results, kTrials);
  out.commit();
  EXPECT_EQ(report.figure_data.size(), conditions.size() + 2);
  EXPECT_EQ(report.figure_data.back(), "fig9_region_B_data.csv");

  const nlohmann::json summary = nlohmann::json::parse(read_text(dir / "summary.json"));
  const auto number_or_nan = [](const nlohmann::json& v) {
    return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
  };
  for (const auto& [figure, region] : {std::pair<std::string, char>{kRegionAFigure, 'A'},
                                       std::pair<std::string, char>{kRegionBFigure, 'B'}}) {
    const auto rows = read_csv(dir / figure_data_file(figure));
    std::vector<std::string> expected;  // no obstacle, then the region's conditions, in order
    for (const auto& c : conditions)
      if (c.region == '-' || c.region == region) expected.push_back(c.name);
    ASSERT_EQ(rows.size(), 2 * expected.size()) << figure;
    for (std::size_t i = 0; i < expected.size(); ++i) {
      const CsvRow& simulated = rows[2 * i];
      const CsvRow& paper = rows[2 * i + 1];
      EXPECT_EQ(simulated.at("condition"), expected[i]);
      EXPECT_EQ(simulated.at("bar"), "simulated");
      EXPECT_EQ(paper.at("condition"), expected[i]);
      EXPECT_EQ(paper.at("bar"), "paper");
      const nlohmann::json* cond = nullptr;
      for (const auto& c : summary.at("conditions"))
        if (c.at("condition") == expected[i]) cond = &c;
      ASSERT_NE(cond, nullptr);
      const auto& s = cond->at("summary");
      EXPECT_EQ(std::stoi(simulated.at("trials_placed")), s.at("trials_placed").get<int>());
      // Exactly the doubles of summary.json.
      EXPECT_EQ(csv_number(simulated.at("placement_error_rms_mean_mm")),
                s.at("placement_error_rms_mm").at("mean").get<double>());
      EXPECT_EQ(csv_number(simulated.at("placement_error_rms_std_mm")),
                s.at("placement_error_rms_mm").at("std").get<double>());
      EXPECT_TRUE(same_or_both_missing(csv_number(paper.at("placement_error_rms_mean_mm")),
                                       number_or_nan(cond->at("paper_placement_error_rms_mm"))));
      // Region A's range is the paper's over all its types; elsewhere the paper gives a value.
      const bool in_a = expected[i].rfind("A_", 0) == 0;
      EXPECT_EQ(paper.at("paper_range_low_mm"), in_a ? "0.504" : "");
      EXPECT_EQ(paper.at("paper_range_high_mm"), in_a ? "0.577" : "");
      EXPECT_EQ(simulated.at("obstacle_type"),
                expected[i] == "no_obstacle" ? "none" : expected[i].substr(7));
    }
  }
}

TEST(FigureData, NumbersReadBackExactlyAndFieldsAreQuotedWhenTheyMustBe) {
  for (double v : {0.1, 1.0 / 3.0, 1e-300, -123456.789e10, 0.577})
    EXPECT_EQ(csv_number(exact(v)), v) << exact(v);
  EXPECT_EQ(exact(std::numeric_limits<double>::quiet_NaN()), "");
  EXPECT_EQ(csv_field("cam_left"), "cam_left");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
}

TEST(FigureFormats, ParsedInOneOrderOrRefused) {
  EXPECT_EQ(parse_figure_formats("png"), std::vector<std::string>{"png"});
  EXPECT_EQ(parse_figure_formats("pdf,png,svg,png"),
            (std::vector<std::string>{"png", "svg", "pdf"}));
  EXPECT_TRUE(parse_figure_formats("none").empty());
  for (const char* bad : {"", "gif", "png,", "PNG", "none,png", "png svg"})
    EXPECT_THROW(parse_figure_formats(bad), UserError) << bad;
}

}  // namespace
}  // namespace sm7::app
