// A sweep's files from its point files: the statistics' columns named as `paper`'s and `compare`'s,
// the results table's numbers (recomputed here by hand), and the figure's data labelled in words.
#include <gtest/gtest.h>

#include <sstream>

#include "app/sweep/sweep_report.hpp"

namespace sm7::app {
namespace {

// Each camera saw the tool at 20 of 21 steps, but the second camera missed steps 3 and 4.
Json trial(int k, double rms, double euclid, double fit) {
  return {
      {"trial", k},
      {"seed", std::to_string(100 + k)},
      {"status", "placed"},
      {"final_position_mm", {1.0, 2.0, 3.0}},
      {"target_mm", {1.0, 2.0, 3.0}},
      {"placement_error_rms_mm", rms},
      {"placement_error_euclid_mm", euclid},
      {"cameras",
       Json::array({{{"fit_rms_px", fit}, {"samples_used", 21}, {"missing_steps", Json::array()}},
                    {{"fit_rms_px", fit / 2}, {"samples_used", 19}, {"missing_steps", {3, 4}}}})},
      {"message", ""}};
}

// Two grid parameters, so each one's panels are the other's values.
Json sweep() {
  Json s;
  s["name"] = "s";
  s["parameters"] =
      Json::array({{{"key", "trajectory.approach_mm[2]"},
                    {"keys", {"trajectory.approach_mm[2]"}},
                    {"random", false}},
                   {{"key", "cameras.count"}, {"keys", {"cameras.count"}}, {"random", false}}});
  return s;
}

Json point(int index, double z, int count, std::vector<Json> trials) {
  return {{"point", index},
          {"parameters", {{"trajectory.approach_mm[2]", z}, {"cameras.count", count}}},
          {"status", "run"},
          {"message", ""},
          {"method", "paper"},
          {"trials", trials}};
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(SweepReport, StatisticsColumnsAreNamedAsPapersAndTheTableHoldsThem) {
  const SweepFiles f = sweep_files(
      sweep(), {point(0, 140, 2, {trial(0, 0.5, 0.9, 0.2), trial(1, 0.7, 1.1, 0.4)}),
                point(1, 150, 2, {trial(0, 0.25, 0.5, 0.1), trial(1, 0.25, 0.5, 0.1)})});
  EXPECT_EQ(
      lines(f.summary_csv)[0],
      "point,trajectory.approach_mm[2],cameras.count,method,status,trials,trials_placed,"
      "placement_error_rms_mean_mm,placement_error_rms_std_mm,placement_error_rms_max_mm,"
      "placement_error_euclid_mean_mm,placement_error_euclid_std_mm,"
      "placement_error_euclid_max_mm,fit_rms_mean_px,fit_rms_max_px,looks_missed_fraction,message");
  // 2 of each trial's 42 looks missed, in every trial: 2 / 42.
  const std::string row = lines(f.summary_csv)[1];
  EXPECT_NEAR(std::stod(row.substr(row.rfind(',', row.size() - 2) + 1)), 2.0 / 42.0, 1e-15) << row;
  EXPECT_NE(lines(f.sweep_csv)[0].find(",fit_rms_max_px,message"), std::string::npos);
  // Point 0: mean (0.5 + 0.7) / 2 = 0.6, sample std |0.7 − 0.5| / sqrt 2 = 0.1414, min 0.5, max
  // 0.7; the worst camera's fit 0.4. Point 1: 0.25 twice, std 0.
  const auto t = lines(f.table);
  ASSERT_EQ(t.size(), 3u) << f.table;
  EXPECT_NE(
      t[0].find("placed | placement error (9), mm:  mean    std    min    max | fit error (8), "
                "px: max"),
      std::string::npos)
      << t[0];
  EXPECT_NE(t[1].find("  2/2  |                          0.600  0.141  0.500  0.700 | 0.400"),
            std::string::npos)
      << t[1];
  EXPECT_NE(t[2].find("  2/2  |                          0.250  0.000  0.250  0.250 | 0.100"),
            std::string::npos)
      << t[2];
  EXPECT_EQ(t[1].rfind("0     140 ", 0), 0u) << t[1];  // the point, then its values, padded
  // Each number stands under its word of the header.
  EXPECT_EQ(t[1].find("0.600") + 5, t[0].find("mean") + 4);
  EXPECT_EQ(t[1].find("0.700") + 5, t[0].find("max |") + 3);
}

TEST(SweepReport, FigureDataLabelsParametersInWordsWithUnits) {
  const SweepFiles f = sweep_files(sweep(), {point(0, 140, 2, {trial(0, 0.5, 0.9, 0.2)}),
                                             point(1, 150, 3, {trial(0, 0.6, 1.0, 0.2)})});
  const auto d = lines(f.figure_data);
  EXPECT_EQ(d[0],
            "parameter,label,x,panel,method,placement_error_rms_mean_mm,placement_error_rms_std_mm,"
            "trials_placed,looks_missed_fraction");
  EXPECT_EQ(d[1].rfind("trajectory.approach_mm[2],\"trajectory approach z, mm\",140,"
                       "number of cameras = 2,paper,0.5,,1,0.047619047619047616",
                       0),
            0u)
      << d[1];
  EXPECT_EQ(
      d[3].rfind("cameras.count,number of cameras,2,trajectory approach z = 140 mm,paper,", 0), 0u)
      << d[3];
}

TEST(SweepReport, ColumnsOfTheFilesAreReservedButTheMethodKey) {
  for (const char* name : {"point", "method", "status", "seed", "trial", "message", "trials_placed",
                           "placement_error_rms_mean_mm", "fit_rms_max_px"})
    EXPECT_TRUE(is_sweep_column(name)) << name;
  for (const char* name : {"k1", "trajectory.approach_mm[2]", "cameras.count", "obstacles"})
    EXPECT_FALSE(is_sweep_column(name)) << name;
}

}  // namespace
}  // namespace sm7::app
