// flow_options: what train-flow and experiment share: the options of a flow's shape and training,
// and the log line of each training epoch.
#pragma once

#include <CLI/CLI.hpp>

#include "flow/flow_model.h"

namespace feasiflow::apps {

// --hidden, --act-norm, --standardise/--no-standardise, --epochs, --patience, --batch-size, --lr,
// --seed, --noise and --threads, each with its range and default.
void add_flow_training_options(CLI::App* sub, flow::FlowConfig& config, flow::FlowTrainingOptions& training, int& threads);

// Sets training.on_epoch to log each epoch (train NLL, val AUROC, time, skipped steps).
void log_flow_epochs(flow::FlowTrainingOptions& training);

}  // namespace feasiflow::apps
