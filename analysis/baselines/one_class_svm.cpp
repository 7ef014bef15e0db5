#include "analysis/baselines/one_class_svm.h"

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include <stdexcept>

#include "analysis/internal/best_on_val.h"
#include "analysis/baselines/internal/opencv_matrix.h"
#include "common/column_standardiser.h"

namespace feasiflow::analysis {

struct OneClassSvm::Impl {
  common::ColumnStandardiser standardiser;
  cv::Ptr<cv::ml::SVM> svm;
  double orientation = 1.0;  // makes higher mean "inside"
  OneClassSvmChoice choice;

  cv::Mat standardised(const Eigen::MatrixXd& x) const { return internal::to_cv_float(standardiser.apply(x)); }

  Eigen::VectorXd raw(const cv::Mat& x) const {
    cv::Mat out;
    svm->predict(x, out, cv::ml::StatModel::RAW_OUTPUT);
    Eigen::VectorXd v(x.rows);
    for (int r = 0; r < x.rows; ++r) v(r) = out.at<float>(r, 0);
    return v;
  }
};

OneClassSvm::OneClassSvm() : impl_(std::make_unique<Impl>()) {}
OneClassSvm::~OneClassSvm() = default;
OneClassSvm::OneClassSvm(OneClassSvm&&) noexcept = default;
OneClassSvm& OneClassSvm::operator=(OneClassSvm&&) noexcept = default;

const OneClassSvmChoice& OneClassSvm::choice() const { return impl_->choice; }

OneClassSvm OneClassSvm::fit(const Eigen::MatrixXd& train, double nu, double gamma) {
  if (train.rows() < 2) throw std::invalid_argument("one-class SVM: needs at least two training vectors");
  OneClassSvm model;
  Impl& m = *model.impl_;
  m.standardiser = common::ColumnStandardiser::fit(train);
  m.svm = cv::ml::SVM::create();
  m.svm->setType(cv::ml::SVM::ONE_CLASS);
  m.svm->setKernel(cv::ml::SVM::RBF);
  m.svm->setNu(nu);
  m.svm->setGamma(gamma);
  m.svm->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 100000, 1e-6));
  const cv::Mat x = m.standardised(train);
  m.svm->train(cv::ml::TrainData::create(x, cv::ml::ROW_SAMPLE, cv::Mat::ones(x.rows, 1, CV_32S)));
  // OpenCV's sign of the raw decision value is its own: far from every training vector the RBF
  // terms vanish, so there the value is the "outside" extreme; orient against it.
  cv::Mat far = cv::Mat::zeros(1, x.cols, CV_32F);
  far.setTo(1e3);
  cv::Mat centre = cv::Mat::zeros(1, x.cols, CV_32F);
  m.orientation = m.raw(centre)(0) >= m.raw(far)(0) ? 1.0 : -1.0;
  m.choice = {nu, gamma, 0.0};
  return model;
}

OneClassSvm OneClassSvm::fit_on_grid(const Eigen::MatrixXd& train, const Eigen::MatrixXd& val, const std::vector<bool>& val_positive,
                                     const OneClassSvmGrid& grid) {
  // ν the outer loop, γ's factor the inner (the first of equal val AUROCs is kept).
  std::vector<std::pair<double, double>> nu_and_factor;
  for (double nu : grid.nu) {
    for (double factor : grid.gamma_factor) nu_and_factor.emplace_back(nu, factor);
  }
  const double d = static_cast<double>(train.cols());
  auto [best, best_auroc] = internal::best_on_val<OneClassSvm>(
      nu_and_factor, [&](const std::pair<double, double>& p) { return fit(train, p.first, p.second / d); }, val, val_positive);
  if (best_auroc < 0) throw std::invalid_argument("one-class SVM: empty parameter grid");
  best.impl_->choice.val_auroc = best_auroc;
  return std::move(best);
}

Eigen::VectorXd OneClassSvm::score(const Eigen::MatrixXd& x) const {
  if (x.cols() != impl_->standardiser.mean.size()) throw std::invalid_argument("one-class SVM: input dimension differs from training");
  if (x.rows() == 0) return {};
  return impl_->orientation * impl_->raw(impl_->standardised(x));
}

}  // namespace feasiflow::analysis
