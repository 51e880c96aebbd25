#include "io/plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <set>
#include <unistd.h>

namespace demcal {
namespace {

namespace fs = std::filesystem;

TEST(ParetoFront, KeepsThePointsNoOtherBeatsOnBothSortedByCost) {
  const std::vector<ParetoPoint> pts = {{"a", 4, 0.1}, {"b", 1, 1.0}, {"c", 2, 0.5}, {"d", 3, 0.6},  // d: c is cheaper and better
                                        {"e", 2, 0.5},                                                // ties c: neither dominates
                                        {"f", 5, 0.1},                                                // a is cheaper, as good
                                        {"g", 0.5, 2.0}};
  const std::vector<int> front = pareto_front(pts);
  EXPECT_EQ(std::set<int>(front.begin(), front.end()), (std::set<int>{0, 1, 2, 4, 6}));
  ASSERT_EQ(front.size(), 5u);
  for (size_t k = 1; k < front.size(); ++k) EXPECT_LE(pts[front[k - 1]].cost, pts[front[k]].cost);
  EXPECT_EQ(front.front(), 6);
  EXPECT_EQ(front.back(), 0);
  EXPECT_TRUE(pareto_front({}).empty());
  EXPECT_EQ(pareto_front({{"only", 1, 1}}), std::vector<int>{0});
}

class Figures : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot is not installed";
    dir = fs::temp_directory_path() / fmt::format("demcal_plot_test_{}_{}", getpid(),
                                                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  void TearDown() override {
    if (!dir.empty()) fs::remove_all(dir);
  }
  std::string png(const std::string& name) const { return (dir / name).string(); }
  // A PNG file, and nothing else left in the folder (no scripts, data or scratch images).
  void expect_only_png(const std::string& name) const {
    std::ifstream in(png(name), std::ios::binary);
    char sig[8] = {};
    in.read(sig, 8);
    EXPECT_EQ(std::string(sig, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << name;
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().extension(), ".png") << e.path();
  }
  bool empty() const { return fs::is_empty(dir); }
  fs::path dir;
};

TEST_F(Figures, LineFigureDrawsAndDropsWhatALogAxisCannotShow) {
  LineSeries a{"it's a series", {1, 2, 3}, {1, 10, 100}}, b{"with zero", {1, 2, 3}, {0, -1, 5}};
  ASSERT_TRUE(line_figure(png("lines.png"), {a, b}, "x (-)", "y's (-)", true));  // quotes in titles survive
  expect_only_png("lines.png");
  // Nothing a log axis can show, or nothing finite: no figure, and no scratch left.
  EXPECT_FALSE(line_figure(png("none.png"), {{"z", {1, 2}, {0, -1}}}, "x", "y", true));
  EXPECT_FALSE(line_figure(png("nan.png"), {{"n", {1}, {NAN}}}, "x", "y", false));
  EXPECT_FALSE(fs::exists(png("none.png")));
  EXPECT_FALSE(fs::exists(png("nan.png")));
  fs::remove(png("lines.png"));
  EXPECT_TRUE(empty());
}

TEST_F(Figures, HeatmapNeedsOneFiniteCell) {
  const std::vector<std::string> labels = {"S3", "S4"};
  ASSERT_TRUE(heatmap_figure(png("h.png"), labels, {{"measured", {0.46, 0.48, NAN, 0.5}}, {"simulated", {0.4, 0.5, 0.47, 0.52}}},
                             "lower", "upper", "mu (-)", true));
  expect_only_png("h.png");
  EXPECT_FALSE(heatmap_figure(png("empty.png"), labels, {{"all NaN", {NAN, NAN, NAN, NAN}}}, "x", "y", "c"));
  EXPECT_FALSE(fs::exists(png("empty.png")));
}

TEST_F(Figures, FieldFigureOfDiscsWithLinesAndLabels) {
  ASSERT_TRUE(field_figure(png("field.png"), {0, 1, 2}, {0, 0, 1}, {0.5, 0.5, 0.5}, {1, 2, 3}, "u (mm)",
                           {{"circle", {0, 1, 2}, {1, 0.5, 1}}}, {{"P1", 1, 0}}, "a field"));
  expect_only_png("field.png");
}

TEST_F(Figures, CategoryMapFigure) {
  ASSERT_TRUE(category_map_figure(png("cat.png"), {"verlet", "euler"}, {0.5, 1, 2}, {0, 0, 1, 1, 2, 2},
                                  {"bounded", "growing", "unstable"}, "dt / t_crit", "map"));
  expect_only_png("cat.png");
}

TEST_F(Figures, BoxFigureWithAReference) {
  ASSERT_TRUE(box_figure(png("box.png"), {{"upper S3", {{"S3", 0.4, 0.45, 0.46, 0.47, 0.5, 0.46, 0.46}}}}, "lower", "mu", "Table 2"));
  expect_only_png("box.png");
}

TEST_F(Figures, BandFigureWithAMissingBandEnd) {
  ASSERT_TRUE(band_figure(png("band.png"), {{"mean", {1, 2, 3}, {1, 2, 3}, {0.5, 1.5, NAN}, {1.5, 2.5, 3.5}}}, "x", "y", "band"));
  expect_only_png("band.png");
}

// A zero error (the reference) on log axes is drawn, at a tenth of the smallest error.
TEST_F(Figures, ParetoFigureOnLogAxesWithAZeroError) {
  ASSERT_TRUE(pareto_figure(png("pareto.png"), {{"reference", 10, 0, false}, {"fast", 1, 0.1, true}, {"slow", 5, 0.01, false}},
                            "cost (s)", "error", "speed", true));
  expect_only_png("pareto.png");
}

// Inputs that cannot make a figure give false and leave nothing behind.
TEST_F(Figures, InputsThatCannotBeDrawnAreRefused) {
  EXPECT_FALSE(field_figure(png("f.png"), {0, 1}, {0}, {0.5, 0.5}, {1, 2}, "u", {}, {}, "sizes differ"));
  EXPECT_FALSE(field_figure(png("f.png"), {0}, {0}, {0.5}, {NAN}, "u", {}, {}, "no finite value"));
  EXPECT_FALSE(category_map_figure(png("c.png"), {"a"}, {1, 2}, {0}, {"x"}, "x", "cells != rows x columns"));
  EXPECT_FALSE(category_map_figure(png("c.png"), {"a"}, {1}, {0}, {}, "x", "no categories"));
  EXPECT_FALSE(box_figure(png("b.png"), {{"no quartiles", {{"S3", NAN, NAN, NAN, NAN, NAN, NAN, 0.5}}}}, "x", "y", "r"));
  EXPECT_FALSE(band_figure(png("d.png"), {{"all NaN", {1}, {NAN}, {0}, {1}}}, "x", "y", "t"));
  EXPECT_FALSE(pareto_figure(png("p.png"), {}, "x", "y", "t", false));
  EXPECT_TRUE(empty());
}

}  // namespace
}  // namespace demcal
