// Plots drawn with OpenCV, text with FreeType (DejaVu Sans from Debian's fonts-dejavu-core):
// histograms by class, ROC and precision–recall curves, 2-D scatter maps, heat maps with a colour bar, and a colour bar
// for renders. Class colours from the Okabe–Ito palette.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "reports/image.h"

namespace feasiflow::reports {

struct Series {
  std::string label;
  std::vector<double> values;  // histogram: samples; curve: y values
  std::vector<double> x;       // curve only
  int colour = 0;              // palette index
};

struct PlotText {
  std::string title, x_label, y_label;
};

// Histograms of each series on shared bins (outlines and translucent fill), with an optional
// vertical marker (e.g. δ) labelled marker_label.
Image histogram_plot(const std::vector<Series>& series, const PlotText& text, int bins = 30,
                     std::optional<double> marker = std::nullopt, const std::string& marker_label = "");

// ROC curves (x: false positive rate, values: true positive rate), the chance diagonal, a legend.
Image roc_plot(const std::vector<Series>& curves, const PlotText& text);

// Precision–recall curves (x: recall, values: precision), a random ranking's level
// (positive_fraction, the positives' share) as a horizontal line, a legend.
Image precision_recall_plot(const std::vector<Series>& curves, const PlotText& text, double positive_fraction);

// Points (x, y) in groups, one colour and legend entry per group.
Image scatter_plot(const std::vector<Series>& groups, const PlotText& text);

// A matrix as a heat map (viridis over [lo, hi]) with a colour bar; a line after row/column split
// (e.g. between the feasible and the infeasible block) when given.
Image heatmap_plot(const Eigen::MatrixXd& matrix, const PlotText& text, double lo, double hi, std::optional<int> split = std::nullopt);

// A vertical colour bar image for renders coloured by value, labelled with the range.
Image colour_bar(const std::vector<double>& values, const std::string& label, int height);

}  // namespace feasiflow::reports
