#include <gtest/gtest.h>

#include <algorithm>

#include <cstdlib>
#include <regex>

#include "geometry/assembly_geometry.h"
#include "reports/colours.h"
#include "reports/plots.h"
#include "reports/render.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

// Fraction of pixels that are not the background white.
double ink(const reports::Image& image) {
  std::size_t coloured = 0;
  for (std::size_t p = 0; p + 2 < image.rgb.size(); p += 3) coloured += !(image.rgb[p] == 255 && image.rgb[p + 1] == 255 && image.rgb[p + 2] == 255);
  return static_cast<double>(coloured) / (image.width * image.height);
}

TEST(Render, DeterministicShadedViews) {
  const auto geometry = test::sample_geometry("l_joint");
  const reports::Image a = reports::render_assembly(geometry), b = reports::render_assembly(geometry);
  EXPECT_EQ(a.width, 480);
  EXPECT_EQ(a.rgb, b.rgb);  // the same pixels for the same scene
  EXPECT_GT(ink(a), 0.2);
  reports::RenderOptions top;
  top.view = reports::RenderOptions::View::top;
  EXPECT_NE(reports::render_assembly(geometry, top).rgb, a.rgb);
  // Colour by value: the parts take the colours given.
  reports::RenderOptions red;
  red.part_colours.assign(geometry.parts.size(), reports::Colour{255, 0, 0});
  red.highlight_contacts = false;
  const reports::Image r = reports::render_assembly(geometry, red);
  std::size_t reddish = 0;
  for (std::size_t p = 0; p + 2 < r.rgb.size(); p += 3) reddish += r.rgb[p] > 60 && r.rgb[p + 1] < 30 && r.rgb[p + 2] < 30;
  EXPECT_GT(reddish, r.rgb.size() / 3 / 50);
}

// The median column of the pixels drawn exactly in colour (the bars' outlines), or -1 for none.
int median_column_of(const reports::Image& image, const reports::Colour& colour) {
  std::vector<int> columns;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::size_t p = 3 * (static_cast<std::size_t>(y) * image.width + x);
      if (image.rgb[p] == colour.r && image.rgb[p + 1] == colour.g && image.rgb[p + 2] == colour.b) columns.push_back(x);
    }
  }
  if (columns.empty()) return -1;
  std::nth_element(columns.begin(), columns.begin() + columns.size() / 2, columns.end());
  return columns[columns.size() / 2];
}

// The histogram puts each class where its values are: the feasible values (1–3) left of the
// infeasible ones (3–5), and the other way round when they are swapped.
TEST(Plots, AHistogramPutsEachClassAtItsValues) {
  const reports::Series feasible{"feasible", {1, 1.5, 2, 2, 2.5, 3}, {}, reports::kFeasibleColour},
      infeasible{"infeasible", {3, 4, 4, 4.5, 5}, {}, reports::kInfeasibleColour};
  const reports::Image plot = reports::histogram_plot({feasible, infeasible}, {"t", "x", "y"}, 10, 3.0, "δ");
  const int left = median_column_of(plot, reports::palette(reports::kFeasibleColour));
  const int right = median_column_of(plot, reports::palette(reports::kInfeasibleColour));
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  EXPECT_LT(left, right);
  // Swapped values, swapped places.
  const reports::Image swapped = reports::histogram_plot({{"feasible", infeasible.values, {}, reports::kFeasibleColour},
                                                          {"infeasible", feasible.values, {}, reports::kInfeasibleColour}},
                                                         {"t", "x", "y"}, 10, 3.0, "δ");
  EXPECT_GT(median_column_of(swapped, reports::palette(reports::kFeasibleColour)),
            median_column_of(swapped, reports::palette(reports::kInfeasibleColour)));
}

TEST(Plots, EveryKindDrawsSomething) {
  const reports::Series a{"feasible", {1, 2, 2, 3, 3, 3}, {}, reports::kFeasibleColour},
      b{"infeasible", {3, 4, 4, 5}, {}, reports::kInfeasibleColour};
  EXPECT_GT(ink(reports::histogram_plot({a, b}, {"t", "x", "y"}, 10, 2.5, "δ")), 0.05);
  EXPECT_GT(ink(reports::roc_plot({{"nf (0.9)", {0, 0.8, 1}, {0, 0.2, 1}, 0}}, {"roc", "fpr", "tpr"})), 0.02);
  EXPECT_GT(ink(reports::scatter_plot({{"g", {1, 2, 3}, {3, 1, 2}, 0}}, {"s", "x", "y"})), 0.02);
  EXPECT_GT(ink(reports::heatmap_plot(Eigen::MatrixXd::Identity(5, 5), {"h", "samples", "cos"}, -1, 1, 2)), 0.3);
  EXPECT_GT(ink(reports::colour_bar({-1, 2}, "value", 300)), 0.05);
}

TEST(Colours, PaletteAndMaps) {
  EXPECT_EQ(reports::palette(0).b, 178);
  EXPECT_EQ(reports::viridis(0).r, 68);
  EXPECT_EQ(reports::viridis(1).g, 231);
  EXPECT_EQ(reports::diverging(0).r, 247);
  EXPECT_GT(reports::diverging(1).r, reports::diverging(-1).r);
}

}  // namespace
}  // namespace feasiflow
