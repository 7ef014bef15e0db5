#include "apps/flow_options.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>

#include "apps/number_checks.h"
#include "apps/switch_option.h"

namespace feasiflow::apps {

void add_flow_training_options(CLI::App* sub, flow::FlowConfig& config, flow::FlowTrainingOptions& training, int& threads) {
  sub->add_option("--hidden", config.hidden, "coupling MLP hidden channels")->check(whole_int(1, 4096))->capture_default_str();
  sub->add_flag("--act-norm", config.act_norm, "ActNorm before each coupling");
  add_switch(sub, "standardise", config.standardise_input, "standardise the flow's input with the training set's mean and std, a fixed first layer",
             "the flow sees the embedding as it is");
  sub->add_option("--epochs", training.epochs, "most epochs per flow")->check(whole_int(1))->capture_default_str();
  sub->add_option("--patience", training.patience, "epochs without a better val AUROC before stopping")->check(whole_int(1))->capture_default_str();
  sub->add_option("--batch-size", training.batch_size, "vectors per step")->check(whole_int(1))->capture_default_str();
  sub->add_option("--lr", training.learning_rate, "Adam learning rate")->check(positive_real())->capture_default_str();
  sub->add_option("--seed", training.seed, "random seed")->check(whole_number(0))->capture_default_str();
  sub->add_option("--noise", training.input_noise, "training noise, a fraction of each coordinate's std")
      ->check(real_number(0.0))->capture_default_str();
  sub->add_option("--threads", threads, "LibTorch threads (0: its default)")->check(whole_int(0))->capture_default_str();
}

void log_flow_epochs(flow::FlowTrainingOptions& training) {
  training.on_epoch = [](const flow::FlowEpochReport& r) {
    // A val log q that is not finite rates the epoch worst (never a silent score): say so.
    const std::string val = std::isfinite(r.val_score) ? fmt::format("val AUROC {:.4f}", r.val_score) : "val log q not finite";
    spdlog::info("  epoch {:3d}: train NLL {:.3f} ({:.4f} bits/dim), {}, {:.1f} s{}{}", r.epoch, r.train_nll, r.train_bits_per_dim, val,
                 r.seconds, r.best ? " (best)" : "",
                 r.skipped_steps ? fmt::format(", {} non-finite steps skipped", r.skipped_steps) : "");
  };
}

}  // namespace feasiflow::apps
