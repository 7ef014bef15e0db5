// Benchmark: how much the GRACE embeddings tell about feasibility, apart from any flow.
//  - supervised probe: an RBF support-vector classifier trained *with labels* (the train, val and
//    unused splits: feasible and infeasible designs) and scored on the test split. Its AUROC
//    bounds from above what a one-class model on the same embeddings can be expected to reach;
//  - one-class reference: the distance to the nearest feasible training embedding (standardised
//    coordinates), a density-free baseline that, like the flow, sees feasible designs only.
// Both per part count, on the test split the Table 1 experiment scores.
// Usage: study_embedding_probe GRACE_MODEL DATA
#include <opencv2/ml.hpp>

#include <cstdio>

#include "analysis/experiment/table1_experiment.h"
#include "analysis/metrics/roc.h"
#include "graph/encoder/grace_model.h"

namespace {

using namespace feasiflow;

struct Embedded {
  Eigen::MatrixXd x;
  std::vector<bool> feasible;
  std::vector<int> n_parts;
};

Embedded embed(const graph::GraceModel& encoder, const std::vector<const std::vector<samples::LoadedAssembly>*>& sets) {
  Embedded e;
  std::vector<graph::GraceGraph> graphs;
  for (const auto* set : sets) {
    for (const auto& a : *set) {
      graphs.push_back(a.graph);
      e.feasible.push_back(a.row.feasible == "true");
      e.n_parts.push_back(a.row.n_parts);
    }
  }
  e.x = encoder.embed(graphs);
  return e;
}

cv::Mat to_mat(const Eigen::MatrixXd& x) {
  cv::Mat m(static_cast<int>(x.rows()), static_cast<int>(x.cols()), CV_32F);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) m.at<float>(r, c) = static_cast<float>(x(r, c));
  return m;
}

// AUROC of scores on the test rows with n parts (higher score = more feasible).
double auroc_for(const Embedded& test, const Eigen::VectorXd& score, int n) {
  std::vector<double> s;
  std::vector<bool> positive;
  for (Eigen::Index i = 0; i < score.size(); ++i) {
    if (test.n_parts[static_cast<std::size_t>(i)] != n) continue;
    s.push_back(score(i));
    positive.push_back(test.feasible[static_cast<std::size_t>(i)]);
  }
  return analysis::auroc(s, positive);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: study_embedding_probe GRACE_MODEL DATA\n");
    return 2;
  }
  graph::configure_process_for_torch();
  const graph::GraceModel encoder = graph::GraceModel::load(argv[1]);
  const analysis::DatasetSplits splits = analysis::load_splits(argv[2]);
  const std::vector<samples::LoadedAssembly> unused = samples::load_assemblies(argv[2], "unused", false);
  const Embedded labelled = embed(encoder, {&splits.train, &splits.val, &unused});
  const Embedded test = embed(encoder, {&splits.test});
  const Embedded train = embed(encoder, {&splits.train});

  // Standardised on the labelled set, as the OC-SVM baseline standardises on its training set.
  const Eigen::RowVectorXd mean = labelled.x.colwise().mean();
  const Eigen::RowVectorXd std_dev =
      ((labelled.x.rowwise() - mean).array().square().colwise().mean().sqrt() + 1e-9).matrix();
  const auto standardised = [&](const Eigen::MatrixXd& x) {
    return Eigen::MatrixXd(((x.rowwise() - mean).array().rowwise() / std_dev.array()).matrix());
  };

  cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
  svm->setType(cv::ml::SVM::C_SVC);
  svm->setKernel(cv::ml::SVM::RBF);
  cv::Mat labels(static_cast<int>(labelled.feasible.size()), 1, CV_32S);
  for (int i = 0; i < labels.rows; ++i) labels.at<int>(i) = labelled.feasible[static_cast<std::size_t>(i)] ? 1 : 0;
  svm->trainAuto(cv::ml::TrainData::create(to_mat(standardised(labelled.x)), cv::ml::ROW_SAMPLE, labels), 5);
  cv::Mat decision;
  svm->predict(to_mat(standardised(test.x)), decision, cv::ml::StatModel::RAW_OUTPUT);
  Eigen::VectorXd supervised(decision.rows);
  for (int i = 0; i < decision.rows; ++i) supervised(i) = decision.at<float>(i);
  // OpenCV's decision value has an arbitrary sign per model: orient it so that feasible is higher
  // on the labelled set it was trained on.
  cv::Mat fitted;
  svm->predict(to_mat(standardised(labelled.x)), fitted, cv::ml::StatModel::RAW_OUTPUT);
  std::vector<double> fitted_scores(static_cast<std::size_t>(fitted.rows));
  for (int i = 0; i < fitted.rows; ++i) fitted_scores[static_cast<std::size_t>(i)] = fitted.at<float>(i);
  if (analysis::auroc(fitted_scores, labelled.feasible) < 0.5) supervised = -supervised;

  const Eigen::MatrixXd train_z = standardised(train.x), test_z = standardised(test.x);
  Eigen::VectorXd nearest(test_z.rows());
  for (Eigen::Index i = 0; i < test_z.rows(); ++i) nearest(i) = -(train_z.rowwise() - test_z.row(i)).rowwise().norm().minCoeff();

  std::printf("embeddings of %s: %zu labelled (train, val, unused), %zu feasible train, %zu test\n", argv[1], labelled.feasible.size(),
              train.feasible.size(), test.feasible.size());
  std::printf("| probe (test AUROC) | 5 parts | 6 parts |\n| --- | --- | --- |\n");
  std::printf("| RBF SVM trained with labels (upper reference) | %.3f | %.3f |\n", auroc_for(test, supervised, 5), auroc_for(test, supervised, 6));
  std::printf("| nearest feasible train embedding (one-class) | %.3f | %.3f |\n", auroc_for(test, nearest, 5), auroc_for(test, nearest, 6));
  return 0;
}
