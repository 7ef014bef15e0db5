// Eigen rows as the float matrix OpenCV's learners take.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace feasiflow::analysis::internal {

inline cv::Mat to_cv_float(const Eigen::MatrixXd& x) {
  cv::Mat m(static_cast<int>(x.rows()), static_cast<int>(x.cols()), CV_32F);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) m.at<float>(r, c) = static_cast<float>(x(r, c));
  return m;
}

}  // namespace feasiflow::analysis::internal
