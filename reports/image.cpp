#include "reports/image.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/input_error.h"
#include "geometry/assembly.h"
#include "reports/internal/opencv_image.h"

namespace feasiflow::reports {

void write_png(const Image& image, const std::filesystem::path& file) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data())), bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", bgr, png)) throw std::runtime_error("cannot encode " + file.string());
  common::write_file_atomically(file, std::string(png.begin(), png.end()));
}

Image read_png(const std::filesystem::path& file) {
  const cv::Mat bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
  if (bgr.empty()) throw common::InputError(file.string(), "", "cannot read the image");
  return from_bgr(bgr);
}

Image from_bgr(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  Image out;
  out.width = rgb.cols;
  out.height = rgb.rows;
  out.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
  return out;
}

Image side_by_side(const std::vector<Image>& images) {
  Image out;
  for (const Image& i : images) out.width += i.width, out.height = std::max(out.height, i.height);
  out.rgb.assign(static_cast<std::size_t>(out.width) * out.height * 3, 255);
  int x0 = 0;
  for (const Image& i : images) {
    for (int y = 0; y < i.height; ++y) {
      std::copy_n(i.rgb.begin() + static_cast<std::ptrdiff_t>(y) * i.width * 3, i.width * 3,
                  out.rgb.begin() + (static_cast<std::ptrdiff_t>(y) * out.width + x0) * 3);
    }
    x0 += i.width;
  }
  return out;
}

}  // namespace feasiflow::reports
