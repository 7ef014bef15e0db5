#include "common/early_stopping.h"

namespace feasiflow::common {

EarlyStoppingResult train_with_early_stopping(int max_epochs, int patience,
                                              const std::function<std::optional<double>(int epoch)>& train_epoch,
                                              const std::function<void(int epoch, double score, bool best)>& epoch_done) {
  EarlyStoppingResult result;
  int since_best = 0;
  for (int epoch = 1; epoch <= max_epochs; ++epoch) {
    const std::optional<double> score = train_epoch(epoch);
    if (!score) break;
    result.epochs_run = epoch;
    const bool best = *score > result.best_score;
    if (best) {
      result.best_score = *score;
      result.best_epoch = epoch;
      since_best = 0;
    } else {
      ++since_best;
    }
    epoch_done(epoch, *score, best);
    if (since_best >= patience) break;
  }
  return result;
}

}  // namespace feasiflow::common
