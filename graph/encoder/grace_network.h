// The GRACE network in LibTorch (docs/reference/grace-original.md): GATv2 convolutions with edge features over
// surface–surface edges, per-graph instance norm and tanh, one surface→part layer, a linear head
// giving each part the logit of "can be assembled next". Many graphs are batched as one disjoint
// graph with batch vectors; nothing depends on the number of parts.
#pragma once

#include <torch/torch.h>

#include <vector>

#include "graph/encoder/grace_embedding.h"
#include "graph/grace_features.h"

namespace feasiflow::graph {

// A batch of graphs as one disjoint graph. Features are float32; indices int64.
struct GraceBatch {
  torch::Tensor surface_x;        // [S, Fs]: grace_surface_feature_names(types)
  torch::Tensor part_x;           // [P, Fp + 1]: grace_part_feature_names(types), then the placed flag
  torch::Tensor edge_index;       // [2, E]: (source, target) surface indices
  torch::Tensor edge_attr;        // [E, Fe]
  torch::Tensor surface_part;     // [S]: the part of each surface (global part index)
  torch::Tensor surface_graph;    // [S]: graph of each surface
  torch::Tensor part_graph;       // [P]: graph of each part
  int64_t n_graphs = 0;
};

// graphs[i] with placed[i] (one flag per part; empty: none placed), in order; part types one-hot
// against types (the catalog the encoder was made for).
GraceBatch make_batch(const std::vector<const GraceGraph*>& graphs, const std::vector<std::vector<bool>>& placed,
                      const std::vector<std::string>& types);

// GATv2 (Brody et al.) with edge features: for each edge j → i,
//   e_ij = aᵀ LeakyReLU(W_s x_j + W_t x_i + W_e a_ij),  α_ij = softmax over the edges into i,
//   out_i = Σ_j α_ij W_s x_j + b.
// With edge messages (an extension; off in the reference network) the edge features also enter
// what is summed: out_i = Σ_j α_ij (W_s x_j + W_m a_ij) + b. Without them distances and contact
// areas reach a surface's state only through the attention weights.
// Homogeneous use adds a self-loop per node whose edge feature is the mean of its incoming ones.
// Bipartite use (source and target node sets differ) adds no self-loops but a root term W_r x_i,
// so the target's own features (the placed flag) reach its output.
struct GATv2ConvImpl : torch::nn::Module {
  GATv2ConvImpl(int64_t in_source, int64_t in_target, int64_t out, int64_t edge_dim, double negative_slope, bool bipartite,
                bool edge_messages = false);
  // x_source [Ns, in_source], x_target [Nt, in_target], edge_index [2, E], edge_attr [E, edge_dim] or undefined.
  torch::Tensor forward(const torch::Tensor& x_source, const torch::Tensor& x_target, const torch::Tensor& edge_index,
                        const torch::Tensor& edge_attr);
  // The attention weights of the last forward call, one per edge (self-loops last).
  torch::Tensor last_attention;

  torch::nn::Linear lin_source{nullptr}, lin_target{nullptr}, lin_edge{nullptr}, lin_root{nullptr}, lin_edge_message{nullptr};
  torch::Tensor attention, bias;
  double negative_slope;
  bool bipartite;
};
TORCH_MODULE(GATv2Conv);

// Instance norm per graph: each channel standardised over the nodes of its graph, then scaled
// and shifted (affine).
struct GraphInstanceNormImpl : torch::nn::Module {
  explicit GraphInstanceNormImpl(int64_t channels);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& graph_of_node, int64_t n_graphs);
  torch::Tensor weight, bias;
};
TORCH_MODULE(GraphInstanceNorm);

struct GraceConfig {
  int64_t hidden = 94;
  int64_t surface_layers = 3;
  double negative_slope = 0.15;
  bool edge_messages = false;  // surface layers: edge features in the messages too (GATv2ConvImpl);
                               // false is the reference network and what older model files hold
  std::vector<std::string> part_types;  // the catalog's type names: the one-hot input columns
};

struct GraceOutput {
  torch::Tensor part_embedding;   // [P, hidden]
  torch::Tensor next_part_logit;  // [P]
};

struct GraceEncoderImpl : torch::nn::Module {
  explicit GraceEncoderImpl(const GraceConfig& config);
  GraceOutput forward(const GraceBatch& batch);
  // Each graph's embedding of the given kind (grace_embedding.h): [n_graphs, hidden], or
  // [n_graphs, 2 · hidden] for surface_messages_spread, [n_graphs, 4 · hidden] for
  // surface_messages_extremes.
  torch::Tensor graph_embedding(const GraceBatch& batch, GraceEmbedding embedding);

  GraceConfig config;
  std::vector<GATv2Conv> surface_convs;
  std::vector<GraphInstanceNorm> surface_norms;
  GATv2Conv part_conv{nullptr};
  GraphInstanceNorm part_norm{nullptr};
  torch::nn::Linear head{nullptr};

 private:
  // The surface layers' final states [S, hidden]; last_messages, when given, receives the last
  // layer's output before its instance norm.
  torch::Tensor surface_states(const GraceBatch& batch, torch::Tensor* last_messages);
};
TORCH_MODULE(GraceEncoder);

// Per-group mean of rows: out[g] = mean of x[i] over i with group[i] = g.
torch::Tensor scatter_mean(const torch::Tensor& x, const torch::Tensor& group, int64_t n_groups);

}  // namespace feasiflow::graph
