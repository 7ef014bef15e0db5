#include "graph/encoder/grace_network.h"

namespace feasiflow::graph {

namespace {

torch::Tensor to_tensor(const Eigen::MatrixXd& m) {
  torch::Tensor t = torch::empty({m.rows(), m.cols()}, torch::kFloat32);
  auto a = t.accessor<float, 2>();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) a[r][c] = static_cast<float>(m(r, c));
  }
  return t;
}

// Softmax of scores over the edges that share a target: exp(s - max_target) / Σ. The per-target
// maximum (a constant for the gradient) is found in a plain loop.
torch::Tensor segment_softmax(const torch::Tensor& scores, const torch::Tensor& target, int64_t n_targets) {
  const torch::Tensor s = scores.detach().to(torch::kFloat64).contiguous();
  const torch::Tensor t = target.contiguous();
  std::vector<double> max_score(static_cast<std::size_t>(n_targets), -std::numeric_limits<double>::infinity());
  const double* sv = s.data_ptr<double>();
  const int64_t* tv = t.data_ptr<int64_t>();
  for (int64_t e = 0; e < s.numel(); ++e) max_score[static_cast<std::size_t>(tv[e])] = std::max(max_score[static_cast<std::size_t>(tv[e])], sv[e]);
  const torch::Tensor max_per_target = torch::tensor(max_score, torch::kFloat64).to(scores.scalar_type());
  const torch::Tensor exp = (scores - max_per_target.index_select(0, target)).exp();
  const torch::Tensor sum = torch::zeros({n_targets}, scores.options()).index_add(0, target, exp);
  return exp / sum.index_select(0, target).clamp_min(1e-16);
}

}  // namespace

torch::Tensor scatter_mean(const torch::Tensor& x, const torch::Tensor& group, int64_t n_groups) {
  const torch::Tensor sum = torch::zeros({n_groups, x.size(1)}, x.options()).index_add(0, group, x);
  const torch::Tensor count = torch::zeros({n_groups}, x.options()).index_add(0, group, torch::ones({x.size(0)}, x.options()));
  return sum / count.clamp_min(1.0).unsqueeze(1);
}

GraceBatch make_batch(const std::vector<const GraceGraph*>& graphs, const std::vector<std::vector<bool>>& placed,
                      const std::vector<std::string>& types) {
  Eigen::Index n_surfaces = 0, n_parts = 0, n_edges = 0;
  for (const GraceGraph* g : graphs) {
    n_surfaces += g->surface_features.rows();
    n_parts += g->part_features.rows();
    n_edges += g->surface_edges.rows();
  }
  const auto n_type_columns = static_cast<Eigen::Index>(types.size()) + 1;
  const Eigen::Index gs = graphs.front()->surface_features.cols(), gp = graphs.front()->part_features.cols();
  const Eigen::Index fs = gs + n_type_columns, fp = gp + n_type_columns, fe = graphs.front()->edge_features.cols();
  Eigen::MatrixXd surface_x(n_surfaces, fs), part_x = Eigen::MatrixXd::Zero(n_parts, fp + 1), edge_attr(n_edges, fe);
  std::vector<int64_t> edge_source, edge_target, surface_part, surface_graph, part_graph;
  Eigen::Index s0 = 0, p0 = 0, e0 = 0;
  for (std::size_t i = 0; i < graphs.size(); ++i) {
    const GraceGraph& g = *graphs[i];
    const Eigen::MatrixXd type = part_type_one_hot(g, types);
    surface_x.block(s0, 0, g.surface_features.rows(), gs) = g.surface_features;
    for (Eigen::Index s = 0; s < g.surface_features.rows(); ++s) {
      surface_x.block(s0 + s, gs, 1, n_type_columns) = type.row(g.surface_part[static_cast<std::size_t>(s)]);
    }
    part_x.block(p0, 0, g.part_features.rows(), gp) = g.part_features;
    part_x.block(p0, gp, g.part_features.rows(), n_type_columns) = type;
    if (!placed.empty() && !placed[i].empty()) {
      for (Eigen::Index p = 0; p < g.part_features.rows(); ++p) part_x(p0 + p, fp) = placed[i][static_cast<std::size_t>(p)] ? 1.0 : 0.0;
    }
    edge_attr.middleRows(e0, g.edge_features.rows()) = g.edge_features;
    for (Eigen::Index e = 0; e < g.surface_edges.rows(); ++e) {
      edge_source.push_back(s0 + g.surface_edges(e, 0));
      edge_target.push_back(s0 + g.surface_edges(e, 1));
    }
    for (int part : g.surface_part) surface_part.push_back(p0 + part);
    surface_graph.insert(surface_graph.end(), static_cast<std::size_t>(g.surface_features.rows()), static_cast<int64_t>(i));
    part_graph.insert(part_graph.end(), static_cast<std::size_t>(g.part_features.rows()), static_cast<int64_t>(i));
    s0 += g.surface_features.rows();
    p0 += g.part_features.rows();
    e0 += g.edge_features.rows();
  }
  auto index = [](const std::vector<int64_t>& v) { return torch::tensor(v, torch::kInt64); };
  GraceBatch b;
  b.surface_x = to_tensor(surface_x);
  b.part_x = to_tensor(part_x);
  b.edge_attr = to_tensor(edge_attr);
  b.edge_index = torch::stack({index(edge_source), index(edge_target)});
  b.surface_part = index(surface_part);
  b.surface_graph = index(surface_graph);
  b.part_graph = index(part_graph);
  b.n_graphs = static_cast<int64_t>(graphs.size());
  return b;
}

GATv2ConvImpl::GATv2ConvImpl(int64_t in_source, int64_t in_target, int64_t out, int64_t edge_dim, double slope, bool is_bipartite,
                             bool edge_messages)
    : negative_slope(slope), bipartite(is_bipartite) {
  lin_source = register_module("lin_source", torch::nn::Linear(torch::nn::LinearOptions(in_source, out).bias(false)));
  lin_target = register_module("lin_target", torch::nn::Linear(torch::nn::LinearOptions(in_target, out).bias(false)));
  if (edge_dim > 0) lin_edge = register_module("lin_edge", torch::nn::Linear(torch::nn::LinearOptions(edge_dim, out).bias(false)));
  if (edge_dim > 0 && edge_messages) {
    lin_edge_message = register_module("lin_edge_message", torch::nn::Linear(torch::nn::LinearOptions(edge_dim, out).bias(false)));
  }
  if (bipartite) lin_root = register_module("lin_root", torch::nn::Linear(torch::nn::LinearOptions(in_target, out).bias(false)));
  attention = register_parameter("attention", torch::empty({out}));
  torch::nn::init::normal_(attention, 0.0, 1.0 / std::sqrt(static_cast<double>(out)));
  bias = register_parameter("bias", torch::zeros({out}));
}

torch::Tensor GATv2ConvImpl::forward(const torch::Tensor& x_source, const torch::Tensor& x_target, const torch::Tensor& edge_index,
                                     const torch::Tensor& edge_attr) {
  torch::Tensor source = edge_index[0], target = edge_index[1], attr = edge_attr;
  const int64_t n_targets = x_target.size(0);
  if (!bipartite) {
    // Self-loops, with the mean of each node's incoming edge features.
    const torch::Tensor nodes = torch::arange(n_targets, edge_index.options());
    if (attr.defined()) attr = torch::cat({attr, scatter_mean(attr, target, n_targets)});
    source = torch::cat({source, nodes});
    target = torch::cat({target, nodes});
  }
  const torch::Tensor h_source = lin_source(x_source), h_target = lin_target(x_target);
  torch::Tensor e = h_source.index_select(0, source) + h_target.index_select(0, target);
  if (lin_edge && attr.defined()) e = e + lin_edge(attr);
  const torch::Tensor score = torch::leaky_relu(e, negative_slope).matmul(attention);
  const torch::Tensor alpha = segment_softmax(score, target, n_targets);
  last_attention = alpha.detach();
  torch::Tensor message = h_source.index_select(0, source);
  if (lin_edge_message && attr.defined()) message = message + lin_edge_message(attr);
  torch::Tensor out = torch::zeros({n_targets, h_source.size(1)}, h_source.options()).index_add(0, target, alpha.unsqueeze(1) * message);
  if (lin_root) out = out + lin_root(x_target);
  return out + bias;
}

GraphInstanceNormImpl::GraphInstanceNormImpl(int64_t channels) {
  weight = register_parameter("weight", torch::ones({channels}));
  bias = register_parameter("bias", torch::zeros({channels}));
}

torch::Tensor GraphInstanceNormImpl::forward(const torch::Tensor& x, const torch::Tensor& graph_of_node, int64_t n_graphs) {
  const torch::Tensor mean = scatter_mean(x, graph_of_node, n_graphs).index_select(0, graph_of_node);
  const torch::Tensor centred = x - mean;
  const torch::Tensor var = scatter_mean(centred * centred, graph_of_node, n_graphs).index_select(0, graph_of_node);
  return centred / (var + 1e-5).sqrt() * weight + bias;
}

GraceEncoderImpl::GraceEncoderImpl(const GraceConfig& c) : config(c) {
  const auto fs = static_cast<int64_t>(grace_surface_feature_names(c.part_types).size());
  const auto fp = static_cast<int64_t>(grace_part_feature_names(c.part_types).size()) + 1;
  const auto fe = static_cast<int64_t>(grace_edge_feature_names().size());
  for (int64_t l = 0; l < c.surface_layers; ++l) {
    const int64_t in = l == 0 ? fs : c.hidden;
    surface_convs.push_back(register_module("surface_conv" + std::to_string(l), GATv2Conv(in, in, c.hidden, fe, c.negative_slope, false, c.edge_messages)));
    surface_norms.push_back(register_module("surface_norm" + std::to_string(l), GraphInstanceNorm(c.hidden)));
  }
  part_conv = register_module("part_conv", GATv2Conv(c.surface_layers > 0 ? c.hidden : fs, fp, c.hidden, 0, c.negative_slope, true));
  part_norm = register_module("part_norm", GraphInstanceNorm(c.hidden));
  head = register_module("head", torch::nn::Linear(c.hidden, 1));
}

torch::Tensor GraceEncoderImpl::surface_states(const GraceBatch& b, torch::Tensor* last_messages) {
  torch::Tensor s = b.surface_x;
  for (std::size_t l = 0; l < surface_convs.size(); ++l) {
    const torch::Tensor messages = surface_convs[l](s, s, b.edge_index, b.edge_attr);
    if (last_messages != nullptr) *last_messages = messages;
    s = torch::tanh(surface_norms[l](messages, b.surface_graph, b.n_graphs));
  }
  return s;
}

GraceOutput GraceEncoderImpl::forward(const GraceBatch& b) {
  const torch::Tensor s = surface_states(b, nullptr);
  const torch::Tensor membership =
      torch::stack({torch::arange(s.size(0), b.surface_part.options()), b.surface_part});
  const torch::Tensor parts = torch::tanh(part_norm(part_conv(s, b.part_x, membership, torch::Tensor()), b.part_graph, b.n_graphs));
  return {parts, head(parts).squeeze(1)};
}

torch::Tensor GraceEncoderImpl::graph_embedding(const GraceBatch& batch, GraceEmbedding embedding) {
  if (embedding == GraceEmbedding::part_mean) return scatter_mean(forward(batch).part_embedding, batch.part_graph, batch.n_graphs);
  if (surface_convs.empty()) throw std::invalid_argument("the surface_messages embeddings need at least one surface layer");
  torch::Tensor last_messages;
  surface_states(batch, &last_messages);
  const torch::Tensor mean = scatter_mean(last_messages, batch.surface_graph, batch.n_graphs);
  if (embedding == GraceEmbedding::surface_messages) return mean;
  // From centred values (E[x²] − E[x]² cancels in float32 where a channel's mean is large next to
  // its spread); the offset keeps the square root's gradient finite where a channel is constant.
  const torch::Tensor centred = last_messages - mean.index_select(0, batch.surface_graph);
  const torch::Tensor variance = scatter_mean(centred * centred, batch.surface_graph, batch.n_graphs);
  const torch::Tensor spread = torch::cat({mean, (variance + 1e-8).sqrt()}, 1);
  if (embedding == GraceEmbedding::surface_messages_spread) return spread;
  // Graph by graph (at most kEmbeddingBatchDesigns per pass): LibTorch's scatter_reduce is beta
  // and warns on every run. amax/amin share a tied extreme's gradient among its surfaces. A graph
  // without surfaces gets zeros, as its mean.
  std::vector<torch::Tensor> maxima, minima;
  for (int64_t g = 0; g < batch.n_graphs; ++g) {
    const torch::Tensor rows = last_messages.index_select(0, (batch.surface_graph == g).nonzero().squeeze(1));
    maxima.push_back(rows.size(0) > 0 ? rows.amax(0) : torch::zeros({last_messages.size(1)}, last_messages.options()));
    minima.push_back(rows.size(0) > 0 ? rows.amin(0) : torch::zeros({last_messages.size(1)}, last_messages.options()));
  }
  return torch::cat({spread, torch::stack(maxima), torch::stack(minima)}, 1);
}

}  // namespace feasiflow::graph
