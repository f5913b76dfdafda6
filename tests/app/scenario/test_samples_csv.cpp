// The samples CSV reader: what it accepts, and a message naming file and line for what it rejects.
#include "app/scenario/samples_csv.hpp"
#include "support_cli.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "app/infra/errors.hpp"

namespace sm7::app {
namespace {

namespace fs = std::filesystem;

// A file in a fresh temporary folder, removed with the fixture.
class SamplesCsv : public ::testing::Test {
 protected:
  std::string write(const std::string& text, const std::string& name = "samples.csv") {
    return dir_.write(name, text).string();
  }

  // The UserError message from reading text, or "" when it reads fine.
  std::string error_of(const std::string& text) {
    try {
      read_samples_csv(write(text));
    } catch (const UserError& e) {
      return e.what();
    }
    return "";
  }

  testing::ScratchDir dir_{"samples_csv"};
};

TEST_F(SamplesCsv, ReadsColumnsInFileOrder) {
  const auto samples = read_samples_csv(write(
      "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px\n1,2,3,4.5,5.25\n-1e2, 0.5 ,+7,1e-3,-0\n"));
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[0].F_mm, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(samples[0].pixel_px, Eigen::Vector2d(4.5, 5.25));
  EXPECT_EQ(samples[0].weight, 1.0);  // absent column: the paper's W = I
  EXPECT_EQ(samples[1].F_mm, Eigen::Vector3d(-100, 0.5, 7));
  EXPECT_EQ(samples[1].pixel_px, Eigen::Vector2d(1e-3, 0));
}

// Files written before the pixel took steps.csv's names call it Xc_px, Yc_px: read the same.
TEST_F(SamplesCsv, OldPixelNamesReadAsTheNewOnes) {
  const std::string rows = "1,2,3,4.5,5.25,0.5\n-1e2,0.5,+7,1e-3,-0,2\n";
  const auto current =
      read_samples_csv(write("Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px,weight\n" + rows));
  const auto old =
      read_samples_csv(write("Fx_mm,Fy_mm,Fz_mm,Xc_px,Yc_px,weight\n" + rows, "o.csv"));
  const auto mixed =
      read_samples_csv(write("Fx_mm,Fy_mm,Fz_mm,Xc_px,detected_y_px,weight\n" + rows, "m.csv"));
  ASSERT_EQ(current.size(), 2u);
  for (const auto* other : {&old, &mixed}) {
    ASSERT_EQ(other->size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_EQ((*other)[i].F_mm, current[i].F_mm);
      EXPECT_EQ((*other)[i].pixel_px, current[i].pixel_px);
      EXPECT_EQ((*other)[i].weight, current[i].weight);
    }
  }
  EXPECT_EQ(current[0].pixel_px, Eigen::Vector2d(4.5, 5.25));
}

TEST_F(SamplesCsv, ColumnOrderDoesNotMatter) {
  const auto a = read_samples_csv(
      write("Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px,weight\n1,2,3,4,5,0.5\n"));
  const auto b = read_samples_csv(
      write("detected_y_px,weight,Fz_mm,detected_x_px,Fx_mm,Fy_mm\n5,0.5,3,4,1,2\n", "b.csv"));
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a[0].F_mm, b[0].F_mm);
  EXPECT_EQ(a[0].pixel_px, b[0].pixel_px);
  EXPECT_EQ(a[0].weight, 0.5);
  EXPECT_EQ(b[0].weight, 0.5);
}

TEST_F(SamplesCsv, ToleratesCrlfBomAndTrailingBlankLines) {
  const auto samples =
      read_samples_csv(write("\xEF\xBB\xBF"
                             "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px,weight\r\n1,2,3,4,5,"
                             "0\r\n6,7,8,9,10,2\r\n\r\n\n  \n"));
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[0].weight, 0.0);
  EXPECT_EQ(samples[1].weight, 2.0);
  EXPECT_EQ(samples[1].pixel_px, Eigen::Vector2d(9, 10));
}

TEST_F(SamplesCsv, ParsesFromAStream) {
  std::istringstream in(
      "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px\n1,2,3,4,5");  // no final newline
  const auto samples = parse_samples_csv(in, "memory");
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0].pixel_px, Eigen::Vector2d(4, 5));
}

TEST_F(SamplesCsv, MissingFileNamesTheFile) {
  const std::string path = (dir_ / "absent.csv").string();
  try {
    read_samples_csv(path);
    FAIL() << "no error";
  } catch (const UserError& e) {
    // no line to name: the file itself is missing.
    EXPECT_NE(std::string(e.what()).find(path + ": "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos) << e.what();
  }
}

// Each error names FILE:LINE and says what was expected.
struct BadCase {
  const char* name;
  const char* text;
  int line;
  const char* says;
};

TEST_F(SamplesCsv, EveryErrorNamesFileAndLine) {
  const BadCase cases[] = {
      {"empty file", "", 1, "empty file"},
      {"only blank lines", "\n\r\n \n", 1, "empty file"},
      {"header only", "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px\n", 2, "no data rows"},
      {"missing column", "Fx_mm,Fy_mm,detected_x_px,detected_y_px\n1,2,3,4\n", 1,
       "missing column 'Fz_mm'"},
      {"unknown column", "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px,colour\n1,2,3,4,5,6\n", 1,
       "unknown column 'colour'"},
      {"duplicate column", "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px,Fx_mm\n1,2,3,4,5,6\n", 1,
       "twice"},
      {"old and new name", "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px,Xc_px\n1,2,3,4,5,6\n", 1,
       "'Xc_px' appears twice (Xc_px is the old name of detected_x_px)"},
      {"text in a number",
       "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px\n1,2,3,4,5\n1,2,abc,4,5\n", 3,
       "'abc' is not a number"},
      {"number with a unit", "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px\n1,2,3mm,4,5\n", 2,
       "not a number"},
      {"empty field", "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px\n1,2,,4,5\n", 2, "empty"},
      {"too few fields", "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px\n1,2,3,4,5\n1,2,3,4\n", 3,
       "4 fields, expected 5"},
      {"too many fields", "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px\n1,2,3,4,5,\n", 2,
       "6 fields, expected 5"},
      {"nan", "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px\n1,2,3,nan,5\n", 2, "not finite"},
      {"inf", "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px\n1,2,-inf,4,5\n", 2, "not finite"},
      {"overflow", "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px\n1,2,1e999,4,5\n", 2,
       "out of range"},
      {"negative weight", "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px,weight\n1,2,3,4,5,-1\n", 2,
       "negative"},
      {"blank line inside",
       "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px\n1,2,3,4,5\n\n1,2,3,4,5\n", 3, "blank line"},
      {"sign twice", "Fx_mm,Fy_mm,Fz_mm,detected_x_px,detected_y_px\n+-1,2,3,4,5\n", 2,
       "not a number"},
  };
  for (const BadCase& c : cases) {
    const std::string message = error_of(c.text);
    const std::string where = (dir_ / "samples.csv").string() + ":" + std::to_string(c.line) + ": ";
    EXPECT_EQ(message.rfind(where, 0), 0u) << c.name << ": " << message;
    EXPECT_NE(message.find(c.says), std::string::npos) << c.name << ": " << message;
    EXPECT_NE(message.find("expected"), std::string::npos) << c.name << ": " << message;
  }
}

}  // namespace
}  // namespace sm7::app
