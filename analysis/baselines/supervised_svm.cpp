#include "analysis/baselines/supervised_svm.h"

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include <algorithm>
#include <stdexcept>

#include "analysis/baselines/internal/opencv_matrix.h"
#include "common/column_standardiser.h"

namespace feasiflow::analysis {

struct SupervisedSvm::Impl {
  common::ColumnStandardiser standardiser;
  cv::Ptr<cv::ml::SVM> svm;
  double orientation = 1.0;  // makes higher mean "positive"
};

SupervisedSvm::SupervisedSvm() : impl_(std::make_unique<Impl>()) {}
SupervisedSvm::~SupervisedSvm() = default;
SupervisedSvm::SupervisedSvm(SupervisedSvm&&) noexcept = default;
SupervisedSvm& SupervisedSvm::operator=(SupervisedSvm&&) noexcept = default;

SupervisedSvm SupervisedSvm::fit(const Eigen::MatrixXd& x, const std::vector<bool>& positive) {
  if (x.rows() < 2 || static_cast<std::size_t>(x.rows()) != positive.size() ||
      std::count(positive.begin(), positive.end(), true) == 0 || std::count(positive.begin(), positive.end(), false) == 0) {
    throw std::invalid_argument("supervised SVM: needs labelled vectors of both classes");
  }
  SupervisedSvm model;
  Impl& m = *model.impl_;
  m.standardiser = common::ColumnStandardiser::fit(x);
  m.svm = cv::ml::SVM::create();
  m.svm->setType(cv::ml::SVM::C_SVC);
  m.svm->setKernel(cv::ml::SVM::RBF);
  m.svm->setC(1.0);
  m.svm->setGamma(1.0 / static_cast<double>(x.cols()));
  m.svm->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 100000, 1e-6));
  cv::Mat labels(static_cast<int>(x.rows()), 1, CV_32S);
  for (int r = 0; r < labels.rows; ++r) labels.at<int>(r, 0) = positive[static_cast<std::size_t>(r)] ? 1 : -1;
  m.svm->train(cv::ml::TrainData::create(internal::to_cv_float(m.standardiser.apply(x)), cv::ml::ROW_SAMPLE, labels));
  // OpenCV's sign of the raw value is its own: orient it so the positives score higher on average.
  const Eigen::VectorXd raw = model.score(x);
  double positive_mean = 0.0, negative_mean = 0.0;
  for (Eigen::Index r = 0; r < raw.size(); ++r) (positive[static_cast<std::size_t>(r)] ? positive_mean : negative_mean) += raw(r);
  const auto n_positive = static_cast<double>(std::count(positive.begin(), positive.end(), true));
  m.orientation = positive_mean / n_positive >= negative_mean / (static_cast<double>(raw.size()) - n_positive) ? 1.0 : -1.0;
  return model;
}

Eigen::VectorXd SupervisedSvm::score(const Eigen::MatrixXd& x) const {
  cv::Mat out;
  impl_->svm->predict(internal::to_cv_float(impl_->standardiser.apply(x)), out, cv::ml::StatModel::RAW_OUTPUT);
  Eigen::VectorXd v(x.rows());
  for (int r = 0; r < out.rows; ++r) v(r) = impl_->orientation * out.at<float>(r, 0);
  return v;
}

}  // namespace feasiflow::analysis
