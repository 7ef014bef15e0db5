// train_with_early_stopping: the epoch loop every trainer shares (the GRACE encoder, the flows):
// train an epoch, score it on validation data, keep the best epoch, stop when the score has not
// improved for `patience` epochs.
#pragma once

#include <functional>
#include <limits>
#include <optional>

namespace feasiflow::common {

struct EarlyStoppingResult {
  int best_epoch = 0;  // 0: no epoch scored better than −∞
  double best_score = -std::numeric_limits<double>::infinity();
  int epochs_run = 0;
};

// Runs epochs 1, 2, … up to max_epochs. train_epoch(e) trains epoch e and returns its validation
// score (higher is better; −∞ never counts as better), or nothing when training cannot go on (the
// loop ends, the best epoch so far stands). epoch_done(e, score, best) follows every scored epoch;
// best says the score beats every earlier one, and that is when the caller keeps the weights. The
// loop stops after `patience` scored epochs in a row without a better score.
EarlyStoppingResult train_with_early_stopping(int max_epochs, int patience,
                                              const std::function<std::optional<double>(int epoch)>& train_epoch,
                                              const std::function<void(int epoch, double score, bool best)>& epoch_done);

}  // namespace feasiflow::common
