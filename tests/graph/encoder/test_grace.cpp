#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "common/input_error.h"
#include "geometry/assembly_geometry.h"
#include "graph/encoder/grace_model.h"
#include "graph/encoder/grace_network.h"
#include "graph/planner/assembly_planner.h"
#include "samples/catalog/part_catalog.h"
#include "samples/generator/assembly_generator.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using graph::GATv2Conv;
constexpr graph::GraceEmbedding kEmbeddings[] = {graph::GraceEmbedding::part_mean, graph::GraceEmbedding::surface_messages,
                                                 graph::GraceEmbedding::surface_messages_spread, graph::GraceEmbedding::surface_messages_extremes};

GATv2Conv hand_layer(double target_weight, bool edge_messages = false) {
  GATv2Conv conv(1, 1, 1, 1, 0.15, false, edge_messages);
  torch::NoGradGuard no_grad;
  if (edge_messages) conv->lin_edge_message->weight.fill_(1.0);
  conv->lin_source->weight.fill_(1.0);
  conv->lin_target->weight.fill_(target_weight);
  conv->lin_edge->weight.fill_(1.0);
  conv->attention.fill_(1.0);
  conv->bias.fill_(0.0);
  return conv;
}

double leaky(double x) { return x > 0 ? x : 0.15 * x; }

// Three nodes x = (1, 2, 3), edges 0 → 2 (feature 1) and 1 → 2 (feature 2), every weight 1 but
// W_t: node 2 attends to 0, 1 and itself (self-loop feature: the mean 1.5 of its incoming ones);
// nodes 0 and 1 only to themselves.
TEST(GATv2, MatchesValuesWorkedOutByHand) {
  for (double wt : {1.0, -2.0}) {
    GATv2Conv conv = hand_layer(wt);
    const torch::Tensor x = torch::tensor({1.0F, 2.0F, 3.0F}).unsqueeze(1);
    const torch::Tensor edges = torch::tensor({0, 1, 2, 2}, torch::kInt64).view({2, 2});
    const torch::Tensor attr = torch::tensor({1.0F, 2.0F}).unsqueeze(1);
    const torch::Tensor out = conv(x, x, edges, attr);
    const double s0 = leaky(1 + wt * 3 + 1), s1 = leaky(2 + wt * 3 + 2), s2 = leaky(3 + wt * 3 + 1.5);
    const double z = std::exp(s0) + std::exp(s1) + std::exp(s2);
    const double expected = (std::exp(s0) * 1 + std::exp(s1) * 2 + std::exp(s2) * 3) / z;
    EXPECT_NEAR(out[2][0].item<double>(), expected, 1e-5) << wt;
    EXPECT_NEAR(out[0][0].item<double>(), 1.0, 1e-6);
    EXPECT_NEAR(out[1][0].item<double>(), 2.0, 1e-6);
    // Attention into node 2 (edges 1, 2 and its self-loop, the last) sums to one.
    const torch::Tensor alpha = conv->last_attention;
    EXPECT_NEAR(alpha[0].item<double>() + alpha[1].item<double>() + alpha[4].item<double>(), 1.0, 1e-6);
    EXPECT_NEAR(alpha[2].item<double>(), 1.0, 1e-6);
    EXPECT_NEAR(alpha[1].item<double>(), std::exp(s1) / z, 1e-6);
  }
}

// The same graph with edge messages (W_m = 1): each summed term is x_j + a_ij, the attention as
// before; nodes 0 and 1 have no incoming edges, so their self-loops carry 0.
TEST(GATv2, EdgeMessagesMatchValuesWorkedOutByHand) {
  GATv2Conv conv = hand_layer(1.0, true);
  const torch::Tensor x = torch::tensor({1.0F, 2.0F, 3.0F}).unsqueeze(1);
  const torch::Tensor edges = torch::tensor({0, 1, 2, 2}, torch::kInt64).view({2, 2});
  const torch::Tensor attr = torch::tensor({1.0F, 2.0F}).unsqueeze(1);
  const torch::Tensor out = conv(x, x, edges, attr);
  const double s0 = leaky(1 + 3 + 1), s1 = leaky(2 + 3 + 2), s2 = leaky(3 + 3 + 1.5);
  const double z = std::exp(s0) + std::exp(s1) + std::exp(s2);
  EXPECT_NEAR(out[2][0].item<double>(), (std::exp(s0) * (1 + 1) + std::exp(s1) * (2 + 2) + std::exp(s2) * (3 + 1.5)) / z, 1e-5);
  EXPECT_NEAR(out[0][0].item<double>(), 1.0, 1e-6);
  EXPECT_NEAR(out[1][0].item<double>(), 2.0, 1e-6);
}

graph::GraceGraph sample_graph(const std::string& name) {
  return graph::make_grace_graph(graph::build_assembly_graph(test::sample_geometry(name)));
}

// Central differences of f at x (double tensors) against its autograd gradient.
void expect_gradient_matches(const std::function<torch::Tensor(const torch::Tensor&)>& f, const torch::Tensor& x0) {
  torch::Tensor x = x0.clone().set_requires_grad(true);
  f(x).backward();
  const torch::Tensor analytic = x.grad().clone();
  torch::NoGradGuard no_grad;
  auto flat = x0.clone().view(-1);
  for (int64_t i = 0; i < flat.numel(); i += std::max<int64_t>(1, flat.numel() / 40)) {
    const double h = 1e-6, keep = flat[i].item<double>();
    flat[i] = keep + h;
    const double up = f(flat.view(x0.sizes())).item<double>();
    flat[i] = keep - h;
    const double down = f(flat.view(x0.sizes())).item<double>();
    flat[i] = keep;
    const double numeric = (up - down) / (2 * h);
    EXPECT_NEAR(analytic.view(-1)[i].item<double>(), numeric, 1e-5 * std::max(1.0, std::abs(numeric))) << "entry " << i;
  }
}

graph::GraceBatch double_batch(const std::vector<const graph::GraceGraph*>& graphs) {
  graph::GraceBatch b = graph::make_batch(graphs, {}, {});
  b.surface_x = b.surface_x.to(torch::kFloat64);
  b.part_x = b.part_x.to(torch::kFloat64);
  b.edge_attr = b.edge_attr.to(torch::kFloat64);
  return b;
}

TEST(GATv2, GradientsMatchFiniteDifferences) {
  for (const bool edge_messages : {false, true}) {
    SCOPED_TRACE(edge_messages ? "edge messages" : "attention only");
    torch::manual_seed(3);
    GATv2Conv conv(4, 4, 5, 2, 0.15, false, edge_messages);
    conv->to(torch::kFloat64);
    const torch::Tensor x = torch::randn({6, 4}, torch::kFloat64);
    const torch::Tensor edges = torch::tensor({0, 1, 2, 3, 4, 5, 1, 2, 3, 0, 0, 4, 1, 3, 5, 2, 3, 0}, torch::kInt64).view({2, 9});
    const torch::Tensor attr = torch::randn({9, 2}, torch::kFloat64);
    const torch::Tensor weights = torch::randn({6, 5}, torch::kFloat64);
    expect_gradient_matches([&](const torch::Tensor& v) { return (conv(v, v, edges, attr) * weights).sum(); }, x);
    expect_gradient_matches([&](const torch::Tensor& a) { return (conv(x, x, edges, a) * weights).sum(); }, attr);
  }
}

// Through the whole encoder, from the continuous input features to the assembly embedding.
TEST(GraceEncoder, EmbeddingGradientsMatchFiniteDifferences) {
  torch::manual_seed(5);
  graph::GraceConfig config;
  config.hidden = 8;
  graph::GraceEncoder encoder(config);
  encoder->to(torch::kFloat64);
  const graph::GraceGraph raw = sample_graph("l_joint");
  const graph::GraceGraph g = graph::normalised(raw, graph::fit_normalisation({raw}));
  const graph::GraceBatch b = double_batch({&g});
  for (const auto kind : kEmbeddings) {
    SCOPED_TRACE(graph::to_string(kind));
    const int64_t values = kind == graph::GraceEmbedding::surface_messages_spread ? 16 : kind == graph::GraceEmbedding::surface_messages_extremes ? 32 : 8;
    const torch::Tensor weights = torch::randn({1, values}, torch::kFloat64);
    expect_gradient_matches([&](const torch::Tensor& s) {
      graph::GraceBatch c = b;
      c.surface_x = s;
      return (encoder->graph_embedding(c, kind) * weights).sum();
    }, b.surface_x);
    expect_gradient_matches([&](const torch::Tensor& e) {
      graph::GraceBatch c = b;
      c.edge_attr = e;
      return (encoder->graph_embedding(c, kind) * weights).sum();
    }, b.edge_attr);
  }
}

// The embeddings by hand from the layers: the mean over parts of the part embeddings, the mean
// over surfaces of the last surface layer's output before its instance norm, that mean beside
// the same values' standard deviation over the surfaces, and both beside their maximum and minimum.
TEST(GraceEncoder, EmbeddingsAreTheMeansTheirNamesSay) {
  torch::manual_seed(4);
  graph::GraceConfig config;
  config.hidden = 6;
  config.edge_messages = true;
  graph::GraceEncoder encoder(config);
  const auto a = sample_graph("l_joint"), b = sample_graph("frame");
  const auto n = graph::fit_normalisation({a, b});
  const auto na = graph::normalised(a, n), nb = graph::normalised(b, n);
  const graph::GraceBatch batch = graph::make_batch({&na, &nb}, {}, {});
  torch::NoGradGuard no_grad;
  torch::Tensor s = batch.surface_x, last;
  for (std::size_t l = 0; l < encoder->surface_convs.size(); ++l) {
    last = encoder->surface_convs[l](s, s, batch.edge_index, batch.edge_attr);
    s = torch::tanh(encoder->surface_norms[l](last, batch.surface_graph, batch.n_graphs));
  }
  const torch::Tensor parts = encoder->forward(batch).part_embedding;
  const torch::Tensor surface_messages = encoder->graph_embedding(batch, graph::GraceEmbedding::surface_messages);
  const torch::Tensor part_mean = encoder->graph_embedding(batch, graph::GraceEmbedding::part_mean);
  const torch::Tensor spread = encoder->graph_embedding(batch, graph::GraceEmbedding::surface_messages_spread);
  const torch::Tensor extremes = encoder->graph_embedding(batch, graph::GraceEmbedding::surface_messages_extremes);
  ASSERT_EQ(surface_messages.sizes(), (std::vector<int64_t>{2, 6}));
  ASSERT_EQ(spread.sizes(), (std::vector<int64_t>{2, 12}));
  ASSERT_EQ(extremes.sizes(), (std::vector<int64_t>{2, 24}));
  for (int64_t g = 0; g < 2; ++g) {
    const torch::Tensor surfaces_of_g = (batch.surface_graph == g).nonzero().squeeze(1);
    const torch::Tensor parts_of_g = (batch.part_graph == g).nonzero().squeeze(1);
    EXPECT_LT((surface_messages[g] - last.index_select(0, surfaces_of_g).mean(0)).abs().max().item<double>(), 1e-5) << g;
    EXPECT_LT((part_mean[g] - parts.index_select(0, parts_of_g).mean(0)).abs().max().item<double>(), 1e-5) << g;
    EXPECT_LT((spread[g].slice(0, 0, 6) - surface_messages[g]).abs().max().item<double>(), 1e-6) << g;
    const torch::Tensor std_dev = last.index_select(0, surfaces_of_g).std(0, /*unbiased=*/false);
    EXPECT_LT((spread[g].slice(0, 6, 12) - std_dev).abs().max().item<double>(), 1e-4) << g;  // 1e-4: the square root's offset of 1e-8
    EXPECT_TRUE(extremes[g].slice(0, 0, 12).equal(spread[g])) << g;
    const torch::Tensor of_g = last.index_select(0, surfaces_of_g);
    EXPECT_LT((extremes[g].slice(0, 12, 18) - std::get<0>(of_g.max(0))).abs().max().item<double>(), 1e-6) << g;
    EXPECT_LT((extremes[g].slice(0, 18, 24) - std::get<0>(of_g.min(0))).abs().max().item<double>(), 1e-6) << g;
  }
}

TEST(GraceEncoder, ReorderingPartsLeavesTheEmbeddingUnchanged) {
  torch::manual_seed(1);
  graph::GraceEncoder encoder(graph::GraceConfig{});
  auto assembly = geometry::read_assembly(test::source_path("samples/data/assemblies/frame"));
  const auto a = graph::make_grace_graph(graph::build_assembly_graph(geometry::derive_assembly_geometry(assembly)));
  std::reverse(assembly.parts.begin(), assembly.parts.end());
  std::swap(assembly.parts[0], assembly.parts[3]);
  const auto b = graph::make_grace_graph(graph::build_assembly_graph(geometry::derive_assembly_geometry(assembly)));
  const auto n = graph::fit_normalisation({a});
  const auto na = graph::normalised(a, n), nb = graph::normalised(b, n);
  torch::NoGradGuard no_grad;
  for (const auto kind : kEmbeddings) {
    const torch::Tensor ea = encoder->graph_embedding(graph::make_batch({&na}, {}, {}), kind);
    const torch::Tensor eb = encoder->graph_embedding(graph::make_batch({&nb}, {}, {}), kind);
    EXPECT_LT((ea - eb).abs().max().item<double>(), 1e-5) << graph::to_string(kind);
  }
}

TEST(GraceEncoder, BatchingGivesTheSameOutputsAsOneGraphAtATime) {
  torch::manual_seed(2);
  graph::GraceEncoder encoder(graph::GraceConfig{});
  const auto a = sample_graph("l_joint"), b = sample_graph("frame"), c = sample_graph("floating_part");
  const auto n = graph::fit_normalisation({a, b, c});
  const auto na = graph::normalised(a, n), nb = graph::normalised(b, n), nc = graph::normalised(c, n);
  torch::NoGradGuard no_grad;
  for (const auto kind : kEmbeddings) {
    const torch::Tensor together = encoder->graph_embedding(graph::make_batch({&na, &nb, &nc}, {}, {}), kind);
    const graph::GraceGraph* each[] = {&na, &nb, &nc};
    for (int i = 0; i < 3; ++i) {
      const torch::Tensor alone = encoder->graph_embedding(graph::make_batch({each[i]}, {}, {}), kind);
      EXPECT_LT((together[i] - alone[0]).abs().max().item<double>(), 1e-5) << graph::to_string(kind) << " " << i;
    }
  }
}

// Feasible generated designs with their planner sequences.
std::vector<graph::GraceTrainingAssembly> generated(const test::TemporaryFolder& folder, int count, std::uint64_t first_seed) {
  samples::write_part_catalog(folder.path() / "parts");
  graph::AssemblyPlanner planner(graph::RobotConfig{});
  geometry::SegmentedMeshCache cache;
  std::vector<graph::GraceTrainingAssembly> out;
  for (std::uint64_t seed = first_seed; static_cast<int>(out.size()) < count; ++seed) {
    geometry::Assembly a = samples::generate_assembly(4, seed, "g" + std::to_string(seed), "../parts");
    for (auto& p : a.parts) p.mesh_file = folder.path() / "parts" / samples::catalog_mesh_file_name(p.type);
    const auto geometry = geometry::derive_assembly_geometry(a, cache);
    const auto plan = planner.plan(geometry);
    if (plan.status != graph::PlanStatus::feasible) continue;
    out.push_back({a.name, graph::make_grace_graph(graph::build_assembly_graph(geometry)), plan.sequences});
  }
  return out;
}

TEST(GraceModel, MemorisesAHandfulAndRoundTrips) {
  test::TemporaryFolder folder;
  const auto few = generated(folder, 3, 100);
  graph::GraceTrainingOptions options;
  options.hidden = 32;
  options.epochs = 150;
  options.patience = 150;
  options.batch_size = 16;
  options.learning_rate = 5e-3;
  std::vector<double> losses;
  options.on_epoch = [&](const graph::GraceEpochReport& r) { losses.push_back(r.train_loss); };
  const graph::GraceModel model = graph::GraceModel::train(few, {}, options);
  EXPECT_LT(losses.back(), 0.5 * losses.front());
  EXPECT_DOUBLE_EQ(model.step_accuracy(few), 1.0);

  model.save(folder.path() / "model");
  const graph::GraceModel loaded = graph::GraceModel::load(folder.path() / "model");
  std::vector<graph::GraceGraph> graphs;
  for (const auto& a : few) graphs.push_back(a.graph);
  EXPECT_EQ(model.embed(graphs), loaded.embed(graphs));
  EXPECT_EQ(model.embed(graphs).cols(), 32);

  // A memorised assembly sequences into one of its valid sequences.
  // A memorised assembly: following confident parts (every branch, threshold 0) the most probable
  // complete sequence is one of its valid ones.
  const graph::SequencingResult s = loaded.sequence(few[0].graph, 0.0);
  ASSERT_FALSE(s.sequences.empty());
  EXPECT_NE(std::find(few[0].sequences.begin(), few[0].sequences.end(), s.sequences.front().parts), few[0].sequences.end());
  EXPECT_GT(s.feasibility_score, 0.0);
}

TEST(GraceModel, TrainingDrivesTheLossDown) {
  test::TemporaryFolder folder;
  const auto train = generated(folder, 12, 300), val = generated(folder, 4, 900);
  graph::GraceTrainingOptions options;
  options.hidden = 32;
  options.epochs = 12;
  std::vector<double> losses;
  options.on_epoch = [&](const graph::GraceEpochReport& r) { losses.push_back(r.train_loss); };
  const graph::GraceModel model = graph::GraceModel::train(train, val, options);
  EXPECT_LT(losses.back(), losses.front());
}

// Each step in two chunks, on two threads when LibTorch may use two: the same losses, val
// accuracies and embeddings as on one thread (each chunk runs single-threaded, their gradients are
// summed in one order), and the caller's thread count is left as it was.
TEST(GraceModel, TrainsTheSameOnOneThreadAndTwo) {
  test::TemporaryFolder folder;
  const auto train = generated(folder, 10, 300), val = generated(folder, 4, 900);
  graph::GraceTrainingOptions options;
  options.hidden = 24;
  options.epochs = 3;
  options.batch_size = 16;
  std::vector<graph::GraceGraph> graphs;
  for (const auto& a : val) graphs.push_back(a.graph);
  const int threads_before = torch::get_num_threads();
  const auto trained_on = [&](int threads) {
    graph::set_torch_threads(threads);
    std::vector<double> history;
    options.on_epoch = [&](const graph::GraceEpochReport& r) { history.insert(history.end(), {r.train_loss, r.val_step_accuracy}); };
    const graph::GraceModel model = graph::GraceModel::train(train, val, options);
    EXPECT_EQ(torch::get_num_threads(), threads);
    torch::set_num_threads(1);  // the embeddings compared are the weights', not the threads'
    return std::make_pair(history, model.embed(graphs));
  };
  const auto [one_history, one_embeddings] = trained_on(1);
  const auto [two_history, two_embeddings] = trained_on(2);
  graph::set_torch_threads(threads_before);
  EXPECT_EQ(one_history, two_history);
  EXPECT_EQ(one_embeddings, two_embeddings);
}

TEST(GraceModel, EdgeMessagesRoundTrip) {
  test::TemporaryFolder folder;
  const auto few = generated(folder, 2, 100);
  graph::GraceTrainingOptions options;
  options.hidden = 8;
  options.epochs = 2;
  options.edge_messages = true;
  const graph::GraceModel model = graph::GraceModel::train(few, {}, options);
  model.save(folder.path() / "model");
  EXPECT_TRUE(nlohmann::json::parse(test::read_text(folder.path() / "model/model.json"))["config"]["edge_messages"].get<bool>());
  std::vector<graph::GraceGraph> graphs;
  for (const auto& a : few) graphs.push_back(a.graph);
  EXPECT_EQ(model.embed(graphs), graph::GraceModel::load(folder.path() / "model").embed(graphs));
  // What it was trained as survives the round trip; any other setting, seed or data size is not it.
  const graph::GraceModel loaded = graph::GraceModel::load(folder.path() / "model");
  EXPECT_TRUE(loaded.trained_as(options, few.size()));
  EXPECT_FALSE(loaded.trained_as(options, few.size() + 1));
  for (const auto& change : std::vector<std::function<void(graph::GraceTrainingOptions&)>>{
           [](auto& o) { o.seed = 2; }, [](auto& o) { o.epochs = 3; }, [](auto& o) { o.hidden = 9; }, [](auto& o) { o.learning_rate = 1e-3; },
           [](auto& o) { o.edge_messages = false; }, [](auto& o) { o.part_types = {"other"}; }}) {
    graph::GraceTrainingOptions other = options;
    change(other);
    EXPECT_FALSE(loaded.trained_as(other, few.size()));
  }
  // A model.json that asks for edge messages over weights without them is an error, never a
  // network with freshly initialised weights.
  options.edge_messages = false;
  graph::GraceModel::train(few, {}, options).save(folder.path() / "plain");
  auto doc = nlohmann::json::parse(test::read_text(folder.path() / "plain/model.json"));
  doc["config"]["edge_messages"] = true;
  test::write_text(folder.path() / "plain/model.json", doc.dump());
  EXPECT_THROW(graph::GraceModel::load(folder.path() / "plain"), common::InputError);
}

TEST(GraceModel, TheEmbeddingIsStoredWithTheModel) {
  test::TemporaryFolder folder;
  const auto few = generated(folder, 2, 100);
  graph::GraceTrainingOptions options;
  options.hidden = 8;
  options.epochs = 1;
  graph::GraceModel model = graph::GraceModel::train(few, {}, options);
  EXPECT_EQ(model.embedding(), graph::GraceEmbedding::surface_messages);
  std::vector<graph::GraceGraph> graphs;
  for (const auto& a : few) graphs.push_back(a.graph);
  const Eigen::MatrixXd surface_messages = model.embed(graphs);
  model.set_embedding(graph::GraceEmbedding::part_mean);
  const Eigen::MatrixXd part_mean = model.embed(graphs);
  EXPECT_GT((surface_messages - part_mean).cwiseAbs().maxCoeff(), 1e-3);
  model.set_embedding(graph::GraceEmbedding::surface_messages_spread);
  EXPECT_EQ(model.embedding_dim(), 16);
  const Eigen::MatrixXd spread = model.embed(graphs);
  ASSERT_EQ(spread.cols(), 16);
  EXPECT_LT((spread.leftCols(8) - surface_messages).cwiseAbs().maxCoeff(), 1e-6);
  model.save(folder.path() / "spread");
  EXPECT_EQ(graph::GraceModel::load(folder.path() / "spread").embed(graphs), spread);
  model.set_embedding(graph::GraceEmbedding::part_mean);
  EXPECT_EQ(model.embedding_dim(), 8);
  model.save(folder.path() / "model");
  const auto file = folder.path() / "model/model.json";
  EXPECT_EQ(nlohmann::json::parse(test::read_text(file))["embedding"], "part_mean");
  EXPECT_EQ(graph::GraceModel::load(folder.path() / "model").embed(graphs), part_mean);

  // Models written before the choice existed embed as they always did: part_mean.
  auto doc = nlohmann::json::parse(test::read_text(file));
  doc.erase("embedding");
  test::write_text(file, doc.dump());
  EXPECT_EQ(graph::GraceModel::load(folder.path() / "model").embedding(), graph::GraceEmbedding::part_mean);
  doc["embedding"] = "part_max";
  test::write_text(file, doc.dump());
  try {
    graph::GraceModel::load(folder.path() / "model");
    ADD_FAILURE() << "an unknown embedding was accepted";
  } catch (const common::InputError& e) {
    EXPECT_EQ(e.field(), "embedding");
    EXPECT_NE(std::string(e.what()).find("one of: surface_messages, part_mean, surface_messages_spread, surface_messages_extremes"), std::string::npos) << e.what();
  }
}

TEST(GraceModel, LoadRejectsAModelOfOtherFeatures) {
  test::TemporaryFolder folder;
  const auto few = generated(folder, 1, 100);
  graph::GraceTrainingOptions options;
  options.hidden = 8;
  options.epochs = 1;
  graph::GraceModel::train(few, {}, options).save(folder.path() / "model");
  auto doc = nlohmann::json::parse(test::read_text(folder.path() / "model/model.json"));
  doc["features"]["edge"].push_back("colour");
  test::write_text(folder.path() / "model/model.json", doc.dump());
  try {
    graph::GraceModel::load(folder.path() / "model");
    FAIL();
  } catch (const common::InputError& e) {
    EXPECT_EQ(e.field(), "features");
  }
}

}  // namespace
}  // namespace feasiflow
