// Benchmark: flow speed with the paper's shapes (d = 94, coupling MLP 47 → 94 → 94 → 94), for the
// paper's two models: 749 blocks over a Gaussian base and 109 blocks over a resampled base.
// Per model: one Adam training step on a batch of 32 (the fused trainer, and LibTorch's autograd
// for comparison; the mean over an epoch of 11 steps after a warm-up epoch), log q of one vector and
// of a batch of 1024 (the fused path, and LibTorch's modules for comparison; the fused path's one
// vector also with bf16 and fp16 weights, and its batch with fp16 weights), parameter count,
// and the peak resident memory of a process that builds the model and runs all of the above.
// Each model runs in its own child process so that the peak memory is its own.
// Usage: bench_flow [BLOCKS:BASE ...]   (default: 749:gaussian 109:resampled)
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "flow/flow_model.h"
#include "graph/encoder/grace_model.h"

namespace {

using namespace feasiflow;
using Clock = std::chrono::steady_clock;

// Median wall time of repeats calls (after one warm-up call), in seconds.
double median_seconds(int repeats, const std::function<void()>& call) {
  call();
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto start = Clock::now();
    call();
    t.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

void run(int blocks, const std::string& base) {
  flow::FlowConfig config;
  config.blocks = blocks;
  config.base = flow::flow_base_from_string(base);
  const Eigen::MatrixXd one = Eigen::MatrixXd::Random(1, 94), batch = Eigen::MatrixXd::Random(1024, 94),
                        train = Eigen::MatrixXd::Random(32 * 11, 94);
  // Two epochs of 11 steps of batch 32; the second's mean step time (the first warms up).
  flow::FlowTrainingOptions options;
  options.epochs = 2;
  options.patience = 100;
  std::vector<double> epoch_seconds;
  options.on_epoch = [&](const flow::FlowEpochReport& r) { epoch_seconds.push_back(r.step_seconds); };
  flow::FlowModel model = flow::FlowModel::train(train, Eigen::MatrixXd::Random(1, 94), config, options);
  const double step = epoch_seconds.back();
  options.fused_training = false;
  flow::FlowModel::train(train, Eigen::MatrixXd::Random(1, 94), config, options);
  const double autograd_step = epoch_seconds.back();
  const double fused_one = median_seconds(200, [&] { model.score(one); });
  model.set_inference_precision(flow::WeightPrecision::bfloat16);
  const double bf16_one = median_seconds(200, [&] { model.score(one); });
  model.set_inference_precision(flow::WeightPrecision::float16);
  const double fp16_one = median_seconds(200, [&] { model.score(one); });
  const double fp16_batch = median_seconds(5, [&] { model.score(batch); });
  model.set_inference_precision(flow::WeightPrecision::float32);
  const double torch_one = median_seconds(20, [&] { model.score_with_torch(one); });
  const double fused_batch = median_seconds(5, [&] { model.score(batch); });
  const double torch_batch = median_seconds(3, [&] { model.score_with_torch(batch); });
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("| %d blocks, %s base | %lld | %.1f ms (LibTorch autograd %.1f ms) | %.2f ms (LibTorch %.1f ms) | %.2f ms / %.2f ms | %.0f ms, %.0f/s (LibTorch %.0f ms, %.0f/s; fp16 %.0f ms) | %.0f MiB |\n",
              blocks, base.c_str(), static_cast<long long>(model.parameter_count()), step * 1e3, autograd_step * 1e3, fused_one * 1e3, torch_one * 1e3,
              bf16_one * 1e3, fp16_one * 1e3, fused_batch * 1e3, 1024 / fused_batch, torch_batch * 1e3, 1024 / torch_batch, fp16_batch * 1e3,
              usage.ru_maxrss / 1024.0);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> models(argv + 1, argv + argc);
  if (models.empty()) models = {"749:gaussian", "109:resampled"};
  std::printf("| flow | parameters | train step, batch 32 | log q, batch 1 | log q, batch 1, bf16 / fp16 weights | log q, batch 1024 | peak memory |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- |\n");
  std::fflush(stdout);
  for (const std::string& m : models) {
    const auto colon = m.find(':');
    const int blocks = std::stoi(m.substr(0, colon));
    const std::string base = colon == std::string::npos ? "gaussian" : m.substr(colon + 1);
    const pid_t child = fork();
    if (child == 0) {
      graph::configure_process_for_torch();
      run(blocks, base);
      std::_Exit(0);
    }
    int status = 0;
    waitpid(child, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return 1;
  }
  return 0;
}
