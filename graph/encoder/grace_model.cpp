#include "graph/encoder/grace_model.h"

#include <dlfcn.h>
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numeric>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include "common/atomic_file.h"
#include "common/distributed/training_group.h"
#include "common/early_stopping.h"
#include "common/input_error.h"
#include "common/internal/scoped_torch_seed.h"
#include "common/json_file.h"
#include "common/staged_folder.h"
#include "geometry/assembly.h"
#include "graph/encoder/grace_network.h"
#include "graph/encoder/internal/caching_cpu_allocator.h"

namespace feasiflow::graph {

namespace {

constexpr const char* kFormat = "feasiflow-grace";
constexpr int kFormatVersion = 1;
constexpr const char* kKind = "GRACE model";

// A training state: graph index, placed flags, valid next parts.
struct State {
  std::size_t graph;
  std::vector<bool> placed;
  std::vector<bool> next;
};

// Every state along the sequences, with the union of the parts that come next from it.
std::vector<State> states_of(const std::vector<GraceTrainingAssembly>& assemblies) {
  std::vector<State> states;
  for (std::size_t a = 0; a < assemblies.size(); ++a) {
    const auto& ids = assemblies[a].graph.part_ids;
    std::map<std::vector<bool>, std::vector<bool>> next_of;
    for (const auto& sequence : assemblies[a].sequences) {
      std::vector<bool> placed(ids.size(), false);
      for (const std::string& id : sequence) {
        const auto p = static_cast<std::size_t>(std::find(ids.begin(), ids.end(), id) - ids.begin());
        if (p >= ids.size()) throw common::InputError(assemblies[a].id, "label.sequences", "unknown part '" + id + "'");
        auto& next = next_of.try_emplace(placed, std::vector<bool>(ids.size(), false)).first->second;
        next[p] = true;
        placed[p] = true;
      }
    }
    for (auto& [placed, next] : next_of) states.push_back({a, placed, next});
  }
  return states;
}

// Every training step, and the validation pass, in two chunks: the first on the calling thread,
// the second on a worker thread where there are two threads (otherwise after the first). The
// chunks' gradients are summed in one order, so one thread and two train the same model (test
// GraceModel.TrainsTheSameOnOneThreadAndTwo); two chunks of single-threaded work use two cores
// better than LibTorch's threads inside each of the step's many small operations
// (docs/results/grace.md).
class TwoChunks {
 public:
  // Two threads where the program set two or more, or set none and the machine has two logical
  // CPUs (LibTorch's default there is one thread per physical core: one on two hyperthreads); each
  // chunk then has half of the threads for LibTorch's own (one each on two: the same numbers as one
  // thread; on more, LibTorch's sums may split differently, within float rounding).
  explicit TwoChunks(int threads_set) : threads_(torch::get_num_threads()) {
    const int threads = threads_set > 0 ? threads_set : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
    torch::set_num_threads(std::max(1, threads / 2));
    if (threads >= 2) worker_ = std::thread([this] { serve(); });
  }
  ~TwoChunks() {
    if (worker_.joinable()) {
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
      }
      wake_.notify_all();
      worker_.join();
    }
    torch::set_num_threads(threads_);
  }
  TwoChunks(const TwoChunks&) = delete;
  TwoChunks& operator=(const TwoChunks&) = delete;

  // first() here and second() on the worker (one thread for the whole training: a thread of each
  // step would start its allocator's arena afresh every time), or both here in turn.
  void run(const std::function<void()>& first, const std::function<void()>& second) {
    if (!worker_.joinable()) {
      first();
      second();
      return;
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      task_ = &second;
      failure_ = nullptr;
    }
    wake_.notify_all();
    std::exception_ptr mine;
    try {
      first();
    } catch (...) {
      mine = std::current_exception();
    }
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return task_ == nullptr; });
    if (mine) std::rethrow_exception(mine);
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  void serve() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      wake_.wait(lock, [this] { return stopping_ || task_ != nullptr; });
      if (task_ == nullptr) return;  // stopping
      const std::function<void()>* task = task_;
      lock.unlock();
      std::exception_ptr failure;
      try {
        (*task)();
      } catch (...) {
        failure = std::current_exception();
      }
      lock.lock();
      failure_ = failure;
      task_ = nullptr;
      done_.notify_all();
    }
  }

  int threads_;
  std::thread worker_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void()>* task_ = nullptr;
  std::exception_ptr failure_;
  bool stopping_ = false;
};

// net_copy's weights set to net's (before each step: the copy computes the second chunk).
void copy_weights(GraceEncoder& net, GraceEncoder& net_copy) {
  torch::NoGradGuard no_grad;
  const std::vector<torch::Tensor> from = net->parameters(), to = net_copy->parameters();
  for (std::size_t i = 0; i < from.size(); ++i) to[i].copy_(from[i]);
}

// net's gradients += net_copy's (the second chunk's), then net_copy's zeroed.
void add_gradients(GraceEncoder& net, GraceEncoder& net_copy) {
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> to = net->parameters();
  const std::vector<torch::Tensor> from = net_copy->parameters();
  for (std::size_t i = 0; i < to.size(); ++i) {
    if (!from[i].grad().defined()) continue;
    if (to[i].grad().defined()) {
      to[i].mutable_grad().add_(from[i].grad());
    } else {
      to[i].mutable_grad() = from[i].grad().clone();
    }
    from[i].grad().zero_();
  }
}

}  // namespace

struct GraceModel::Impl {
  GraceConfig config;
  GraceEmbedding embedding = GraceEmbedding::part_mean;
  mutable GraceEncoder encoder{nullptr};  // forward() is not const in LibTorch
  FeatureNormalisation normalisation;
  double threshold = 0.87;
  nlohmann::json training;

  // Logits of every part for a batch of states, by net (the encoder or a copy of it).
  torch::Tensor logits(GraceEncoder& net, const std::vector<GraceGraph>& graphs, const std::vector<State>& states, std::size_t begin,
                       std::size_t end) const {
    std::vector<const GraceGraph*> members;
    std::vector<std::vector<bool>> placed;
    for (std::size_t i = begin; i < end; ++i) {
      members.push_back(&graphs[states[i].graph]);
      placed.push_back(states[i].placed);
    }
    return net->forward(make_batch(members, placed, config.part_types)).next_part_logit;
  }

  // States [begin, end) whose most probable unplaced part is a right next part, by net.
  std::size_t right_next_parts(GraceEncoder& net, const std::vector<GraceGraph>& graphs, const std::vector<State>& states, std::size_t first,
                               std::size_t last) const {
    torch::NoGradGuard no_grad;  // grad mode is per thread
    std::size_t right = 0;
    for (std::size_t begin = first; begin < last; begin += 512) {
      const std::size_t end = std::min(last, begin + 512);
      const torch::Tensor l = logits(net, graphs, states, begin, end);
      auto a = l.accessor<float, 1>();
      int64_t offset = 0;
      for (std::size_t i = begin; i < end; ++i) {
        const auto n = static_cast<int64_t>(states[i].placed.size());
        int64_t best = -1;
        for (int64_t p = 0; p < n; ++p) {
          if (!states[i].placed[static_cast<std::size_t>(p)] && (best < 0 || a[offset + p] > a[offset + best])) best = p;
        }
        if (best >= 0 && states[i].next[static_cast<std::size_t>(best)]) ++right;
        offset += n;
      }
    }
    return right;
  }

  // The share of states whose most probable unplaced part is a right next part; with a group,
  // each process judges its share of the states and the counts are summed. With chunks, the two
  // halves of the share are judged by the encoder and by its copy (chunks.second, of the same
  // weights) at once.
  double accuracy(const std::vector<GraceGraph>& graphs, const std::vector<State>& states, const common::TrainingGroup& group,
                  TwoChunks* chunks = nullptr, GraceEncoder* copy = nullptr) const {
    if (states.empty()) return 0.0;
    const std::pair<std::size_t, std::size_t> share = group.share(states.size());
    const std::size_t first = share.first, last = share.second;  // plain names: lambdas below capture them
    std::size_t right = 0;
    if (chunks && copy) {
      const std::size_t middle = first + (last - first + 1) / 2;
      std::size_t right_second = 0;
      chunks->run([&] { right = right_next_parts(encoder, graphs, states, first, middle); },
                  [&] { right_second = right_next_parts(*copy, graphs, states, middle, last); });
      right += right_second;
    } else {
      right = right_next_parts(encoder, graphs, states, first, last);
    }
    return group.sum({static_cast<double>(right)})[0] / static_cast<double>(states.size());
  }

  std::vector<GraceGraph> normalise(const std::vector<GraceTrainingAssembly>& assemblies) const {
    std::vector<GraceGraph> graphs;
    for (const auto& a : assemblies) graphs.push_back(normalised(a.graph, normalisation));
    return graphs;
  }
};

void configure_process_for_torch() {
  internal::install_caching_cpu_allocator();
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20);
  if (std::getenv("OPENBLAS_NUM_THREADS") == nullptr) {
    using SetThreads = void (*)(int);
    if (auto set_threads = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set_threads(1);
  }
}

namespace {
int threads_set_by_program = 0;  // set_torch_threads' count (0: LibTorch's default)
}  // namespace

void set_torch_threads(int threads) {
  threads_set_by_program = threads;
  if (threads > 0) torch::set_num_threads(threads);
}

GraceModel::GraceModel() : impl_(std::make_unique<Impl>()) {}
GraceModel::~GraceModel() = default;
GraceModel::GraceModel(GraceModel&&) noexcept = default;
GraceModel& GraceModel::operator=(GraceModel&&) noexcept = default;

int GraceModel::embedding_dim() const {
  const auto hidden = static_cast<int>(impl_->config.hidden);
  switch (impl_->embedding) {
    case GraceEmbedding::surface_messages_spread: return 2 * hidden;
    case GraceEmbedding::surface_messages_extremes: return 4 * hidden;
    default: return hidden;
  }
}
const std::vector<std::string>& GraceModel::part_types() const { return impl_->config.part_types; }
GraceEmbedding GraceModel::embedding() const { return impl_->embedding; }
void GraceModel::set_embedding(GraceEmbedding embedding) { impl_->embedding = embedding; }
double GraceModel::threshold() const { return impl_->threshold; }

bool GraceModel::trained_as(const GraceTrainingOptions& o, std::size_t train_assemblies) const {
  const GraceConfig& c = impl_->config;
  const nlohmann::json& t = impl_->training;
  if (c.hidden != o.hidden || c.surface_layers != o.surface_layers || c.negative_slope != o.negative_slope || c.edge_messages != o.edge_messages ||
      (!o.part_types.empty() && c.part_types != o.part_types) || !t.is_object()) {
    return false;
  }
  const auto same = [&](const char* key, const auto& value) { return t.contains(key) && t[key] == nlohmann::json(value); };
  const bool epochs = t.contains("epochs") ? same("epochs", o.epochs) && same("patience", o.patience)
                                           : t.contains("history") && t["history"].size() == static_cast<std::size_t>(o.epochs);
  return epochs && same("seed", o.seed) && same("batch_size", o.batch_size) && same("learning_rate", o.learning_rate) &&
         same("placed_penalty", o.placed_penalty) && same("train_assemblies", train_assemblies) && impl_->threshold == o.threshold;
}
const FeatureNormalisation& GraceModel::normalisation() const { return impl_->normalisation; }

GraceModel GraceModel::train(const std::vector<GraceTrainingAssembly>& train, const std::vector<GraceTrainingAssembly>& val,
                             const GraceTrainingOptions& options) {
  if (train.empty()) throw common::InputError("train split", "", "no feasible training assemblies");
  const common::ScopedTorchSeed seeded(options.seed);
  GraceModel model;
  Impl& m = *model.impl_;
  m.config = {options.hidden, options.surface_layers, options.negative_slope, options.edge_messages, options.part_types};
  if (m.config.part_types.empty()) {
    std::set<std::string> seen;
    for (const auto& a : train) seen.insert(a.graph.part_types.begin(), a.graph.part_types.end());
    seen.erase("");
    m.config.part_types.assign(seen.begin(), seen.end());
  }
  m.threshold = options.threshold;
  m.embedding = options.embedding;
  std::vector<GraceGraph> raw;
  for (const auto& a : train) raw.push_back(a.graph);
  m.normalisation = fit_normalisation(raw);
  m.encoder = GraceEncoder(m.config);
  const std::vector<GraceGraph> train_graphs = m.normalise(train), val_graphs = m.normalise(val);
  std::vector<State> train_states = states_of(train);
  const std::vector<State> val_states = states_of(val);
  if (train_states.empty()) throw common::InputError("train split", "label.sequences", "no sequences to learn from");

  const common::TrainingGroup alone;
  const common::TrainingGroup& group = options.group != nullptr ? *options.group : alone;
  group.broadcast_parameters(m.encoder->parameters());  // one start for all (the seed gives it too)
  torch::optim::Adam optimiser(m.encoder->parameters(), torch::optim::AdamOptions(options.learning_rate));
  TwoChunks chunks(threads_set_by_program);
  GraceEncoder second_chunk(m.config);  // the second chunk's copy of the weights
  copy_weights(m.encoder, second_chunk);
  std::mt19937_64 rng(options.seed);
  std::stringstream best_weights;
  nlohmann::json history = nlohmann::json::array();
  GraceEpochReport report;
  std::chrono::steady_clock::time_point start;
  auto train_epoch = [&](int epoch) -> std::optional<double> {
    start = std::chrono::steady_clock::now();
    std::shuffle(train_states.begin(), train_states.end(), rng);
    m.encoder->train();
    double loss_sum = 0.0;
    std::size_t batches = 0;
    for (std::size_t begin = 0; begin < train_states.size(); begin += static_cast<std::size_t>(options.batch_size)) {
      const std::size_t end = std::min(train_states.size(), begin + static_cast<std::size_t>(options.batch_size));
      // The batch's loss is a mean over all of its parts (BCE) and its placed parts (penalty):
      // each process sums its share's terms over the whole batch's counts, so that the group's
      // summed gradients are the gradient of the whole batch's loss.
      double parts = 0.0, placed_parts = 0.0;
      for (std::size_t i = begin; i < end; ++i) {
        parts += static_cast<double>(train_states[i].placed.size());
        placed_parts += static_cast<double>(std::count(train_states[i].placed.begin(), train_states[i].placed.end(), true));
      }
      const auto [share_begin, share_end] = group.share(end - begin);
      const std::size_t mine_begin = begin + share_begin, mine_end = begin + share_end;
      // The loss terms of states [from, to) by net, their gradients accumulated in net.
      const auto chunk_loss = [&](GraceEncoder& net, std::size_t from, std::size_t to) {
        if (to <= from) return 0.0;
        std::vector<float> target, placed;
        for (std::size_t i = from; i < to; ++i) {
          for (std::size_t p = 0; p < train_states[i].next.size(); ++p) {
            target.push_back(train_states[i].next[p] ? 1.0F : 0.0F);
            placed.push_back(train_states[i].placed[p] ? 1.0F : 0.0F);
          }
        }
        const torch::Tensor logit = m.logits(net, train_graphs, train_states, from, to);
        const torch::Tensor t = torch::tensor(target), is_placed = torch::tensor(placed);
        const torch::Tensor bce = torch::binary_cross_entropy_with_logits(logit, t, {}, {}, at::Reduction::Sum) / parts;
        const torch::Tensor penalty = (torch::sigmoid(logit) * is_placed).sum() / std::max(1.0, placed_parts);
        const torch::Tensor loss = (1.0 - options.placed_penalty) * bce + options.placed_penalty * penalty;
        loss.backward();
        return loss.item<double>();
      };
      optimiser.zero_grad();
      const std::size_t middle = mine_begin + (mine_end - mine_begin + 1) / 2;
      double first_loss = 0.0, second_loss = 0.0;
      chunks.run([&] { first_loss = chunk_loss(m.encoder, mine_begin, middle); },
                 [&] { second_loss = chunk_loss(second_chunk, middle, mine_end); });
      add_gradients(m.encoder, second_chunk);
      loss_sum += first_loss + second_loss;
      group.sum_gradients(m.encoder->parameters());
      optimiser.step();
      copy_weights(m.encoder, second_chunk);
      ++batches;
    }
    loss_sum = group.sum({loss_sum})[0];
    m.encoder->eval();
    report = GraceEpochReport{};
    report.epoch = epoch;
    report.train_loss = loss_sum / static_cast<double>(batches);
    report.val_step_accuracy = val_states.empty() ? m.accuracy(train_graphs, train_states, group, &chunks, &second_chunk)
                                                  : m.accuracy(val_graphs, val_states, group, &chunks, &second_chunk);
    if (!std::isfinite(report.train_loss)) throw std::runtime_error("training diverged: non-finite loss at epoch " + std::to_string(epoch));
    return report.val_step_accuracy;
  };
  auto epoch_done = [&](int, double, bool best) {
    report.best = best;
    if (best) {
      best_weights.str("");
      torch::save(m.encoder, best_weights);
    }
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    history.push_back({{"epoch", report.epoch}, {"train_loss", report.train_loss}, {"val_step_accuracy", report.val_step_accuracy},
                       {"seconds", report.seconds}});
    if (options.on_epoch) options.on_epoch(report);
  };
  const common::EarlyStoppingResult stopped = common::train_with_early_stopping(options.epochs, options.patience, train_epoch, epoch_done);
  torch::load(m.encoder, best_weights);
  m.encoder->eval();
  m.training = {{"best_epoch", stopped.best_epoch}, {"val_step_accuracy", stopped.best_score}, {"seed", options.seed},
                {"epochs", options.epochs}, {"patience", options.patience},
                {"train_assemblies", train.size()}, {"train_states", train_states.size()}, {"val_states", val_states.size()},
                {"learning_rate", options.learning_rate}, {"batch_size", options.batch_size},
                {"placed_penalty", options.placed_penalty}, {"history", history}};
  return model;
}

void GraceModel::check_folder(const std::filesystem::path& folder, const std::string& field) {
  common::checked_folder_target(folder, "model.json", field, kKind);
}

void GraceModel::save(const std::filesystem::path& folder) const {
  common::StagedFolder staged(folder, "model.json", "", kKind);
  const nlohmann::json doc = {{"format", kFormat},
                              {"format_version", kFormatVersion},
                              {"config", {{"hidden", impl_->config.hidden}, {"surface_layers", impl_->config.surface_layers},
                                          {"negative_slope", impl_->config.negative_slope},
                                          {"edge_messages", impl_->config.edge_messages}, {"part_types", impl_->config.part_types}}},
                              {"features", {{"surface", grace_surface_feature_names(impl_->config.part_types)},
                                            {"part", grace_part_feature_names(impl_->config.part_types)},
                                            {"edge", grace_edge_feature_names()}}},
                              {"normalisation", normalisation_to_json(impl_->normalisation)},
                              {"threshold", impl_->threshold},
                              {"embedding", to_string(impl_->embedding)},
                              {"training", impl_->training},
                              {"versions", {{"libtorch", TORCH_VERSION}}}};
  std::stringstream weights;
  torch::save(impl_->encoder, weights);
  common::write_file_atomically(staged.path() / "grace.pt", weights.str());
  common::write_file_atomically(staged.path() / "model.json", doc.dump(2) + "\n");
  staged.commit();
}

GraceModel GraceModel::load(const std::filesystem::path& folder) {
  const std::string file = (folder / "model.json").string();
  const nlohmann::json doc = common::read_versioned_json_file(file, "a GRACE model", kFormat, kFormatVersion);
  GraceModel model;
  Impl& m = *model.impl_;
  try {
    // Models written before edge messages existed have none; before catalogs, no part_types (their
    // feature names hold them).
    m.config = {doc.at("config").at("hidden").get<int64_t>(), doc.at("config").at("surface_layers").get<int64_t>(),
                doc.at("config").at("negative_slope").get<double>(), doc.at("config").value("edge_messages", false),
                doc.at("config").contains("part_types")
                    ? doc.at("config").at("part_types").get<std::vector<std::string>>()
                    : part_types_of_feature_names(doc.at("features").at("surface").get<std::vector<std::string>>())};
    m.normalisation = normalisation_from_json(doc.at("normalisation"));
    m.threshold = doc.at("threshold").get<double>();
    m.training = doc.value("training", nlohmann::json());
  } catch (const nlohmann::json::exception& e) {
    throw common::InputError(file, "config", e.what());
  } catch (const std::invalid_argument& e) {
    throw common::InputError(file, "normalisation", e.what());
  }
  if (m.config.hidden < 1 || m.config.hidden > 4096 || m.config.surface_layers < 1 || m.config.surface_layers > 64) {
    throw common::InputError(file, "config", "hidden must be in [1, 4096] and surface_layers in [1, 64]");
  }
  if (m.config.part_types.size() > 64) throw common::InputError(file, "config.part_types", "at most 64 part types");
  const nlohmann::json expected = {{"surface", grace_surface_feature_names(m.config.part_types)},
                                   {"part", grace_part_feature_names(m.config.part_types)},
                                   {"edge", grace_edge_feature_names()}};
  if (doc.value("features", nlohmann::json()) != expected) {
    throw common::InputError(file, "features", "the model was trained on other features than this build computes");
  }
  if (!(m.threshold >= 0.0 && m.threshold <= 1.0)) throw common::InputError(file, "threshold", "must be a probability in [0, 1]");
  try {
    m.embedding = grace_embedding_from_string(doc.value("embedding", std::string("part_mean")));
  } catch (const std::exception& e) {
    throw common::InputError(file, "embedding", e.what());
  }
  m.encoder = GraceEncoder(m.config);
  try {
    torch::load(m.encoder, (folder / "grace.pt").string());
  } catch (const c10::Error&) {
    throw common::InputError((folder / "grace.pt").string(), "", "cannot load weights (do they match model.json's config?)");
  }
  m.encoder->eval();
  return model;
}

std::vector<std::vector<double>> GraceModel::next_part_probabilities(const GraceGraph& graph,
                                                                     const std::vector<std::vector<bool>>& states) const {
  torch::NoGradGuard no_grad;
  const GraceGraph g = normalised(graph, impl_->normalisation);
  std::vector<const GraceGraph*> members(states.size(), &g);
  const torch::Tensor p = torch::sigmoid(impl_->encoder->forward(make_batch(members, states, impl_->config.part_types)).next_part_logit);
  auto a = p.accessor<float, 1>();
  std::vector<std::vector<double>> out;
  const auto n = static_cast<int64_t>(g.part_ids.size());
  for (std::size_t s = 0; s < states.size(); ++s) {
    std::vector<double> row;
    for (int64_t k = 0; k < n; ++k) row.push_back(a[static_cast<int64_t>(s) * n + k]);
    out.push_back(row);
  }
  return out;
}

double GraceModel::step_accuracy(const std::vector<GraceTrainingAssembly>& assemblies) const {
  return impl_->accuracy(impl_->normalise(assemblies), states_of(assemblies), common::TrainingGroup());
}

SequencingResult GraceModel::sequence(const GraceGraph& graph, double threshold, std::size_t max_sequences) const {
  const double t = threshold < 0 ? impl_->threshold : threshold;
  const std::size_t n = graph.part_ids.size();
  SequencingResult result;
  std::vector<std::size_t> order;
  std::vector<double> steps;
  std::function<void(const std::vector<bool>&)> walk = [&](const std::vector<bool>& placed) {
    if (result.sequences.size() >= max_sequences) return;
    if (order.size() == n) {
      SequencePrediction s;
      for (std::size_t p : order) s.parts.push_back(graph.part_ids[p]);
      s.step_probabilities = steps;
      s.probability = std::accumulate(steps.begin(), steps.end(), 1.0, std::multiplies<double>());
      result.sequences.push_back(s);
      return;
    }
    const std::vector<double> probability = next_part_probabilities(graph, {placed}).front();
    for (std::size_t p = 0; p < n; ++p) {
      if (placed[p] || probability[p] <= t) continue;
      std::vector<bool> next = placed;
      next[p] = true;
      order.push_back(p);
      steps.push_back(probability[p]);
      walk(next);
      order.pop_back();
      steps.pop_back();
    }
  };
  walk(std::vector<bool>(n, false));
  std::stable_sort(result.sequences.begin(), result.sequences.end(),
                   [](const SequencePrediction& a, const SequencePrediction& b) { return a.probability > b.probability; });
  if (!result.sequences.empty()) {
    const auto& best = result.sequences.front().step_probabilities;
    result.feasibility_score = *std::min_element(best.begin(), best.end());
  }
  return result;
}

Eigen::MatrixXd GraceModel::embed(const std::vector<GraceGraph>& graphs) const {
  torch::NoGradGuard no_grad;
  Eigen::MatrixXd out(static_cast<Eigen::Index>(graphs.size()), embedding_dim());
  for (std::size_t begin = 0; begin < graphs.size(); begin += kEmbeddingBatchDesigns) {
    const std::size_t end = std::min(graphs.size(), begin + kEmbeddingBatchDesigns);
    std::vector<GraceGraph> normalised_graphs;
    for (std::size_t i = begin; i < end; ++i) normalised_graphs.push_back(normalised(graphs[i], impl_->normalisation));
    std::vector<const GraceGraph*> members;
    for (const auto& g : normalised_graphs) members.push_back(&g);
    const torch::Tensor e = impl_->encoder->graph_embedding(make_batch(members, {}, impl_->config.part_types), impl_->embedding).contiguous();
    auto a = e.accessor<float, 2>();
    for (int64_t r = 0; r < e.size(0); ++r) {
      for (int64_t c = 0; c < e.size(1); ++c) out(static_cast<Eigen::Index>(begin) + r, c) = a[r][c];
    }
  }
  return out;
}

GraceFeatureGradient GraceModel::embedding_gradient(const GraceGraph& graph, const Eigen::VectorXd& weight) const {
  if (weight.size() != embedding_dim()) throw std::invalid_argument("embedding_gradient: one weight per embedding value");
  const GraceGraph g = normalised(graph, impl_->normalisation);
  GraceBatch batch = make_batch({&g}, {}, impl_->config.part_types);
  batch.surface_x.requires_grad_(true);
  batch.part_x.requires_grad_(true);
  batch.edge_attr.requires_grad_(true);
  const torch::Tensor e = impl_->encoder->graph_embedding(batch, impl_->embedding)[0];
  const torch::Tensor w = torch::from_blob(const_cast<double*>(weight.data()), {weight.size()}, torch::kFloat64).to(torch::kFloat32);
  const auto grads = torch::autograd::grad({(e * w).sum()}, {batch.surface_x, batch.part_x, batch.edge_attr}, {}, false, false, true);
  // Normalised features are (raw − mean) / std: ∂/∂raw = ∂/∂normalised / std.
  auto to_raw = [](const torch::Tensor& grad, Eigen::Index rows, const Eigen::RowVectorXd& std_dev) {
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(rows, std_dev.size());
    if (!grad.defined()) return out;
    const torch::Tensor c = grad.to(torch::kFloat64).contiguous();
    auto a = c.accessor<double, 2>();
    for (Eigen::Index r = 0; r < rows; ++r)
      for (Eigen::Index k = 0; k < std_dev.size(); ++k) out(r, k) = a[r][k] / std_dev(k);
    return out;
  };
  const FeatureNormalisation& n = impl_->normalisation;
  return {to_raw(grads[0], graph.surface_features.rows(), n.surface_std), to_raw(grads[1], graph.part_features.rows(), n.part_std),
          to_raw(grads[2], graph.edge_features.rows(), n.edge_std)};
}

}  // namespace feasiflow::graph
