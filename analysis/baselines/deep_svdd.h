// Deep SVDD (Ruff et al., ICML 2018), the one-class network baseline: a small network φ without
// biases maps a standardised embedding to 32 values, trained on feasible designs only to pull
// them towards a fixed centre c (the mean of φ over the training set at initialisation); a
// design's score is minus its squared distance ‖φ(x) − c‖² (higher = more like the training set).
// Without biases and with c fixed, φ cannot map everything onto c at no cost (the collapse the
// paper warns of).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "common/column_standardiser.h"

namespace feasiflow::analysis {

struct DeepSvddOptions {
  int hidden = 64;                // the one hidden layer's width (leaky ReLU)
  int output = 32;                // the dimension of the hypersphere's space
  int epochs = 100;
  int batch_size = 128;
  double learning_rate = 1e-3;    // Adam
  double weight_decay = 1e-6;     // the paper's λ‖W‖², through Adam's decay
  std::uint64_t seed = 1;
};

class DeepSvdd {
 public:
  // train: [n, d] feasible training vectors (n ≥ 2). Deterministic for a seed.
  static DeepSvdd fit(const Eigen::MatrixXd& train, const DeepSvddOptions& options = {});
  // Scores of the rows of x ([n]): −‖φ(x) − c‖².
  Eigen::VectorXd score(const Eigen::MatrixXd& x) const;
  // Mean squared distance of the training set after training (the objective reached).
  double train_objective() const { return train_objective_; }

 private:
  struct Network;
  common::ColumnStandardiser standardiser_;
  std::shared_ptr<Network> network_;
  double train_objective_ = 0.0;
};

}  // namespace feasiflow::analysis
