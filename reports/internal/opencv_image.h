// Conversions between Image and OpenCV matrices, for the reports' .cpp files only.
#pragma once

#include <opencv2/core.hpp>

#include "reports/image.h"

namespace feasiflow::reports {

// A BGR 8-bit matrix (OpenCV's channel order) as an RGB Image.
Image from_bgr(const cv::Mat& bgr);

}  // namespace feasiflow::reports
