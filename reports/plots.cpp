#include "reports/plots.h"

#include <fmt/format.h>

#include <opencv2/freetype.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "reports/colours.h"
#include "reports/internal/opencv_image.h"

namespace feasiflow::reports {

namespace {

constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr int kWidth = 640, kHeight = 440;

cv::Scalar bgr(const Colour& c) { return {static_cast<double>(c.b), static_cast<double>(c.g), static_cast<double>(c.r)}; }

cv::Ptr<cv::freetype::FreeType2> font() {
  static cv::Ptr<cv::freetype::FreeType2> f = [] {
    if (!std::filesystem::exists(kFont)) throw std::runtime_error(std::string("plots: font not found: ") + kFont + " (fonts-dejavu-core)");
    auto ft = cv::freetype::createFreeType2();
    ft->loadFontData(kFont, 0);
    return ft;
  }();
  return f;
}

enum class Align { left, centre, right };

void text(cv::Mat& img, const std::string& s, cv::Point at, int size, Align align = Align::left, bool vertical = false) {
  int baseline = 0;
  const cv::Size box = font()->getTextSize(s, size, -1, &baseline);
  if (vertical) {
    cv::Mat t(box.height + baseline + 4, box.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
    font()->putText(t, s, {2, box.height + 1}, size, cv::Scalar(30, 30, 30), -1, cv::LINE_AA, true);
    cv::Mat r;
    cv::rotate(t, r, cv::ROTATE_90_COUNTERCLOCKWISE);
    const cv::Rect roi(at.x - r.cols / 2, at.y - r.rows / 2, r.cols, r.rows);
    if ((roi & cv::Rect(0, 0, img.cols, img.rows)) == roi) r.copyTo(img(roi));
    return;
  }
  const int x = align == Align::left ? at.x : align == Align::centre ? at.x - box.width / 2 : at.x - box.width;
  font()->putText(img, s, {x, at.y + box.height / 2}, size, cv::Scalar(30, 30, 30), -1, cv::LINE_AA, true);
}

// "Nice" ticks covering [lo, hi].
std::vector<double> ticks(double lo, double hi) {
  const double span = hi - lo > 0 ? hi - lo : 1.0;
  const double raw = span / 5.0, magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / magnitude < 1.5 ? magnitude : raw / magnitude < 3.5 ? 2 * magnitude : raw / magnitude < 7.5 ? 5 * magnitude : 10 * magnitude;
  // Counted, not stepped: far from zero (a log q of -1e17) a step can be below the spacing of
  // doubles, and t += step would never end.
  const double first = std::ceil(lo / step), count = std::floor((hi + 1e-9 * span) / step) - first + 1;
  std::vector<double> out;
  for (int i = 0; i < std::min(count, 20.0); ++i) {
    const double t = (first + i) * step;
    // Far from zero neighbouring ticks can round to one value, or outside the range: kept once,
    // inside it.
    if (t < lo - 1e-9 * span || t > hi + 1e-9 * span || (!out.empty() && t <= out.back())) continue;
    out.push_back(std::abs(t) < 1e-12 * span ? 0.0 : t);
  }
  return out;
}

std::string tick_label(double v) {
  const double a = std::abs(v);
  if (a != 0 && (a >= 1e5 || a < 1e-3)) return fmt::format("{:.1e}", v);
  return fmt::format("{:g}", std::round(v * 1e6) / 1e6);
}

// A plot area with data ranges, axes, ticks, labels and a legend.
struct Axes {
  cv::Mat img{kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255)};
  cv::Rect area{78, 44, kWidth - 78 - 24, kHeight - 44 - 62};
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;

  cv::Point at(double x, double y) const {
    return {area.x + static_cast<int>(std::lround((x - x0) / (x1 - x0) * area.width)),
            area.y + area.height - static_cast<int>(std::lround((y - y0) / (y1 - y0) * area.height))};
  }

  void frame(const PlotText& t) {
    for (double v : ticks(x0, x1)) {
      const cv::Point p = at(v, y0);
      cv::line(img, {p.x, area.y}, {p.x, area.y + area.height}, cv::Scalar(235, 235, 235), 1);
      cv::line(img, p, {p.x, p.y + 5}, cv::Scalar(60, 60, 60), 1);
      text(img, tick_label(v), {p.x, p.y + 16}, 13, Align::centre);
    }
    for (double v : ticks(y0, y1)) {
      const cv::Point p = at(x0, v);
      cv::line(img, {area.x, p.y}, {area.x + area.width, p.y}, cv::Scalar(235, 235, 235), 1);
      cv::line(img, p, {p.x - 5, p.y}, cv::Scalar(60, 60, 60), 1);
      text(img, tick_label(v), {p.x - 8, p.y}, 13, Align::right);
    }
    cv::rectangle(img, area, cv::Scalar(60, 60, 60), 1);
    text(img, t.title, {kWidth / 2, 20}, 17, Align::centre);
    text(img, t.x_label, {area.x + area.width / 2, kHeight - 20}, 15, Align::centre);
    text(img, t.y_label, {16, area.y + area.height / 2}, 15, Align::left, true);
  }

  void legend(const std::vector<std::pair<std::string, int>>& entries, bool top_right = true) {
    int y = area.y + 14;
    const int x = top_right ? area.x + area.width - 230 : area.x + 12;
    // A white box under the entries keeps them readable over the data.
    const cv::Rect box(x - 6, y - 12, 222, static_cast<int>(entries.size()) * 22 + 4);
    cv::rectangle(img, box, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(img, box, cv::Scalar(200, 200, 200), 1);
    for (const auto& [label, colour] : entries) {
      cv::rectangle(img, {x, y - 6, 18, 12}, bgr(palette(colour)), cv::FILLED);
      text(img, label, {x + 26, y}, 14);
      y += 22;
    }
  }
};

std::pair<double, double> range_of(const std::vector<Series>& series, bool use_x) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& s : series) {
    for (double v : use_x ? s.x : s.values) {
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
  }
  if (!std::isfinite(lo)) return {0.0, 1.0};
  if (hi - lo < 1e-12) lo -= 0.5, hi += 0.5;
  const double pad = (hi - lo) * 0.04;
  return {lo - pad, hi + pad};
}

}  // namespace

Image histogram_plot(const std::vector<Series>& series, const PlotText& text_, int bins, std::optional<double> marker,
                     const std::string& marker_label) {
  Axes a;
  auto [lo, hi] = range_of(series, false);
  if (marker && std::isfinite(*marker)) lo = std::min(lo, *marker), hi = std::max(hi, *marker);
  const double width = (hi - lo) / bins;
  std::vector<std::vector<double>> density;
  double top = 0;
  for (const auto& s : series) {
    std::vector<double> d(static_cast<std::size_t>(bins), 0.0);
    for (double v : s.values) {
      if (!std::isfinite(v)) continue;
      d[std::min<std::size_t>(static_cast<std::size_t>((v - lo) / width), d.size() - 1)] += 1.0 / (s.values.size() * width);
    }
    top = std::max(top, *std::max_element(d.begin(), d.end()));
    density.push_back(d);
  }
  a.x0 = lo, a.x1 = hi, a.y0 = 0, a.y1 = top > 0 ? top * 1.12 : 1.0;
  a.frame(text_);
  std::vector<std::pair<std::string, int>> legend;
  for (std::size_t s = 0; s < series.size(); ++s) {
    const cv::Scalar c = bgr(palette(series[s].colour));
    cv::Mat overlay = a.img.clone();
    for (int b = 0; b < bins; ++b) {
      const cv::Point p0 = a.at(lo + b * width, 0), p1 = a.at(lo + (b + 1) * width, density[s][static_cast<std::size_t>(b)]);
      cv::rectangle(overlay, cv::Rect(p0, p1), c, cv::FILLED);
    }
    cv::addWeighted(overlay, 0.35, a.img, 0.65, 0, a.img);
    for (int b = 0; b < bins; ++b) {
      const cv::Point p0 = a.at(lo + b * width, 0), p1 = a.at(lo + (b + 1) * width, density[s][static_cast<std::size_t>(b)]);
      cv::rectangle(a.img, cv::Rect(p0, p1), c, 1);
    }
    legend.push_back({fmt::format("{} (n = {})", series[s].label, series[s].values.size()), series[s].colour});
  }
  if (marker && std::isfinite(*marker)) {
    const cv::Point p0 = a.at(*marker, a.y0), p1 = a.at(*marker, a.y1);
    cv::line(a.img, p0, p1, cv::Scalar(0, 0, 0), 2);
    text(a.img, marker_label, {p1.x + 4, p1.y + 10}, 13);
  }
  a.legend(legend, false);
  return from_bgr(a.img);
}

namespace {

// Curves on a square unit plot with a grey reference line from (0, y_start) to (1, y_end), and a
// legend to the right of it.
Image unit_curves_plot(const std::vector<Series>& curves, const PlotText& text_, double y_start, double y_end) {
  Axes a;
  a.area = {78, 44, kHeight - 44 - 62, kHeight - 44 - 62};  // square
  a.frame(text_);
  cv::line(a.img, a.at(0, y_start), a.at(1, y_end), cv::Scalar(160, 160, 160), 1, cv::LINE_AA);
  std::vector<std::pair<std::string, int>> legend;
  for (const auto& c : curves) {
    std::vector<cv::Point> points;
    for (std::size_t i = 0; i < c.x.size() && i < c.values.size(); ++i) points.push_back(a.at(c.x[i], c.values[i]));
    cv::polylines(a.img, points, false, bgr(palette(c.colour)), 2, cv::LINE_AA);
    legend.push_back({c.label, c.colour});
  }
  int y = a.area.y + 14;
  for (const auto& [label, colour] : legend) {
    const int x = a.area.x + a.area.width + 16;
    cv::rectangle(a.img, {x, y - 6, 18, 12}, bgr(palette(colour)), cv::FILLED);
    text(a.img, label, {x + 24, y}, 13);
    y += 22;
  }
  return from_bgr(a.img);
}

}  // namespace

Image roc_plot(const std::vector<Series>& curves, const PlotText& text_) { return unit_curves_plot(curves, text_, 0.0, 1.0); }

Image precision_recall_plot(const std::vector<Series>& curves, const PlotText& text_, double positive_fraction) {
  return unit_curves_plot(curves, text_, positive_fraction, positive_fraction);
}

Image scatter_plot(const std::vector<Series>& groups, const PlotText& text_) {
  Axes a;
  std::tie(a.x0, a.x1) = range_of(groups, true);
  std::tie(a.y0, a.y1) = range_of(groups, false);
  a.frame(text_);
  std::vector<std::pair<std::string, int>> legend;
  for (const auto& g : groups) {
    for (std::size_t i = 0; i < g.x.size() && i < g.values.size(); ++i) {
      cv::circle(a.img, a.at(g.x[i], g.values[i]), 3, bgr(palette(g.colour)), cv::FILLED, cv::LINE_AA);
    }
    legend.push_back({fmt::format("{} (n = {})", g.label, g.x.size()), g.colour});
  }
  a.legend(legend);
  return from_bgr(a.img);
}

Image heatmap_plot(const Eigen::MatrixXd& m, const PlotText& text_, double lo, double hi, std::optional<int> split) {
  cv::Mat img(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const int size = kHeight - 44 - 40, x0 = 40, y0 = 44;
  const auto n = static_cast<int>(m.rows());
  for (int r = 0; r < size; ++r) {
    for (int c = 0; c < size; ++c) {
      const int i = n ? r * n / size : 0, j = n ? c * n / size : 0;
      const double v = n ? m(i, j) : 0.0;
      img.at<cv::Vec3b>(y0 + r, x0 + c) = cv::Vec3b(viridis((v - lo) / (hi - lo)).b, viridis((v - lo) / (hi - lo)).g, viridis((v - lo) / (hi - lo)).r);
    }
  }
  if (split && n > 0) {
    const int s = *split * size / n;
    cv::line(img, {x0 + s, y0}, {x0 + s, y0 + size}, cv::Scalar(255, 255, 255), 2);
    cv::line(img, {x0, y0 + s}, {x0 + size, y0 + s}, cv::Scalar(255, 255, 255), 2);
  }
  cv::rectangle(img, {x0, y0, size, size}, cv::Scalar(60, 60, 60), 1);
  text(img, text_.title, {kWidth / 2, 20}, 17, Align::centre);
  text(img, text_.x_label, {x0 + size / 2, kHeight - 20}, 15, Align::centre);
  // Colour bar.
  const int bx = x0 + size + 40;
  for (int r = 0; r < size; ++r) {
    const Colour c = viridis(1.0 - static_cast<double>(r) / (size - 1));
    cv::line(img, {bx, y0 + r}, {bx + 20, y0 + r}, bgr(c), 1);
  }
  cv::rectangle(img, {bx, y0, 20, size}, cv::Scalar(60, 60, 60), 1);
  for (double t : ticks(lo, hi)) {
    const int y = y0 + static_cast<int>(std::lround((hi - t) / (hi - lo) * (size - 1)));
    cv::line(img, {bx + 20, y}, {bx + 25, y}, cv::Scalar(60, 60, 60), 1);
    text(img, tick_label(t), {bx + 29, y}, 13);
  }
  text(img, text_.y_label, {bx + 90, y0 + size / 2}, 15, Align::left, true);
  return from_bgr(img);
}

Image colour_bar(const std::vector<double>& values, const std::string& label, int height) {
  cv::Mat img(height, 150, CV_8UC3, cv::Scalar(255, 255, 255));
  double lo = 0.0, hi = 0.0;
  for (double v : values) lo = std::min(lo, v), hi = std::max(hi, v);
  const bool signed_values = lo < 0.0;
  const double span = std::max(std::abs(lo), std::abs(hi)), top = signed_values ? span : hi, bottom = signed_values ? -span : 0.0;
  const int y0 = 30, bar = height - 60;
  for (int r = 0; r < bar; ++r) {
    const double t = 1.0 - static_cast<double>(r) / std::max(1, bar - 1);
    cv::line(img, {20, y0 + r}, {42, y0 + r}, bgr(signed_values ? diverging(2 * t - 1) : viridis(t)), 1);
  }
  cv::rectangle(img, {20, y0, 22, bar}, cv::Scalar(60, 60, 60), 1);
  text(img, tick_label(top), {48, y0}, 13);
  text(img, tick_label(bottom), {48, y0 + bar}, 13);
  if (signed_values) text(img, "0", {48, y0 + bar / 2}, 13);
  text(img, label, {8, 12}, 13);
  return from_bgr(img);
}

}  // namespace feasiflow::reports
