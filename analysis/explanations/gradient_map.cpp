#include "analysis/explanations/gradient_map.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "geometry/assembly_checks.h"
#include "graph/assembly_graph.h"
#include "graph/grace_features.h"

namespace feasiflow::analysis {

namespace {

std::vector<bool> continuous_columns(const std::vector<std::string>& names) {
  std::vector<bool> out;
  for (const auto& n : names) out.push_back(n != "contact" && n != "same_part" && n != "surface_count");
  return out;
}

// The derivatives of one row of features (continuous columns only), and their sensitivity.
std::vector<FeatureDerivative> derivatives(const Eigen::RowVectorXd& gradient, const Eigen::RowVectorXd& std_dev,
                                           const std::vector<std::string>& names, double& sensitivity) {
  const std::vector<bool> continuous = continuous_columns(names);
  std::vector<FeatureDerivative> out;
  sensitivity = 0.0;
  for (Eigen::Index k = 0; k < gradient.size(); ++k) {
    if (!continuous[static_cast<std::size_t>(k)]) continue;
    out.push_back({names[static_cast<std::size_t>(k)], gradient(k), gradient(k) * std_dev(k)});
    sensitivity += std::abs(out.back().per_std);
  }
  return out;
}

}  // namespace

GradientMap gradient_map(const FeasibilityScorer& model, const geometry::Assembly& assembly, geometry::SegmentedMeshCache& cache,
                         const GradientMapOptions& options) {
  const geometry::AssemblyGeometry geometry = geometry::derive_assembly_geometry(assembly, cache);
  const graph::GraceGraph graph = graph::make_grace_graph(graph::build_assembly_graph(geometry));
  GradientMap map;
  map.delta = model.threshold();
  map.score_kind = model.score_kind();
  map.score_name = model.score_name();
  map.score = model.score({graph}, {assembly.name})[0];
  const graph::GraceFeatureGradient g = model.score_feature_gradient(graph);
  const graph::FeatureNormalisation& n = model.feature_normalisation();
  const auto surface_names = graph::surface_feature_names(), part_names = graph::part_feature_names(),
             edge_names = graph::grace_edge_feature_names();

  const int n_parts = static_cast<int>(graph.part_ids.size());
  for (int p = 0; p < n_parts; ++p) {
    PartAttribution a;
    a.part = p;
    a.id = graph.part_ids[static_cast<std::size_t>(p)];
    derivatives(g.part.row(p), n.part_std, part_names, a.sensitivity);
    map.parts.push_back(a);
  }
  for (Eigen::Index s = 0; s < graph.surface_features.rows(); ++s) {
    SurfaceAttribution a;
    a.surface = static_cast<int>(s);
    a.part = graph.surface_part[static_cast<std::size_t>(s)];
    a.features = derivatives(g.surface.row(s), n.surface_std, surface_names, a.sensitivity);
    map.parts[static_cast<std::size_t>(a.part)].sensitivity += a.sensitivity;
    map.surfaces.push_back(a);
  }
  // Edges summed per unordered part pair (both directions of each undirected edge).
  const auto contact_column = std::find(edge_names.begin(), edge_names.end(), "contact") - edge_names.begin();
  std::map<std::pair<int, int>, std::pair<Eigen::RowVectorXd, bool>> pairs;
  for (Eigen::Index e = 0; e < graph.surface_edges.rows(); ++e) {
    int a = graph.surface_part[static_cast<std::size_t>(graph.surface_edges(e, 0))];
    int b = graph.surface_part[static_cast<std::size_t>(graph.surface_edges(e, 1))];
    if (a > b) std::swap(a, b);
    auto [it, inserted] = pairs.try_emplace({a, b}, Eigen::RowVectorXd::Zero(g.edge.cols()), false);
    it->second.first += g.edge.row(e);
    it->second.second = it->second.second || graph.edge_features(e, contact_column) > 0.5;
  }
  for (const auto& [key, value] : pairs) {
    ContactAttribution c;
    c.part_a = key.first;
    c.part_b = key.second;
    c.in_contact = value.second;
    c.features = derivatives(value.first, n.edge_std, edge_names, c.sensitivity);
    map.parts[static_cast<std::size_t>(c.part_a)].sensitivity += c.part_a == c.part_b ? c.sensitivity : c.sensitivity / 2;
    if (c.part_a != c.part_b) map.parts[static_cast<std::size_t>(c.part_b)].sensitivity += c.sensitivity / 2;
    map.contacts.push_back(c);
  }

  if (options.translations) {
    // Directed edges keyed by their surfaces, to match the edges of the shifted designs.
    std::map<std::pair<int, int>, Eigen::Index> edge_of;
    for (Eigen::Index e = 0; e < graph.surface_edges.rows(); ++e) edge_of[{graph.surface_edges(e, 0), graph.surface_edges(e, 1)}] = e;
    const double h = options.step_mm;
    for (int p = 0; p < n_parts; ++p) {
      for (int axis = 0; axis < 2; ++axis) {
        Eigen::Vector2d step = Eigen::Vector2d::Zero();
        step(axis) = h;
        const auto probe = [&](const Eigen::Vector2d& translation_mm) {
          return graph::make_grace_graph(
              graph::build_assembly_graph(geometry::derive_moved_geometry(geometry::moved(assembly, p, translation_mm), p, geometry, cache)));
        };
        const graph::GraceGraph plus = probe(step), minus = probe(-step);
        std::map<std::pair<int, int>, Eigen::Index> minus_edge;
        for (Eigen::Index e = 0; e < minus.surface_edges.rows(); ++e) minus_edge[{minus.surface_edges(e, 0), minus.surface_edges(e, 1)}] = e;
        double derivative = 0.0;
        for (Eigen::Index e = 0; e < plus.surface_edges.rows(); ++e) {
          const std::pair<int, int> key{plus.surface_edges(e, 0), plus.surface_edges(e, 1)};
          const auto here = edge_of.find(key), there = minus_edge.find(key);
          if (here == edge_of.end() || there == minus_edge.end()) continue;
          derivative += g.edge.row(here->second).dot(plus.edge_features.row(e) - minus.edge_features.row(there->second)) / (2 * h);
        }
        map.parts[static_cast<std::size_t>(p)].score_per_mm(axis) = derivative;
      }
    }
  }
  return map;
}

std::vector<int> parts_by_sensitivity(const GradientMap& map) {
  std::vector<int> order(map.parts.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return map.parts[static_cast<std::size_t>(a)].sensitivity > map.parts[static_cast<std::size_t>(b)].sensitivity; });
  return order;
}

nlohmann::json to_json(const GradientMap& map) {
  auto features = [](const std::vector<FeatureDerivative>& f) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& d : f) out[d.feature] = {{"per_unit", d.per_unit}, {"per_std", d.per_std}};
    return out;
  };
  nlohmann::json parts = nlohmann::json::array(), surfaces = nlohmann::json::array(), contacts = nlohmann::json::array();
  for (const auto& p : map.parts) {
    parts.push_back({{"part", p.id}, {"sensitivity", p.sensitivity},
                     {"score_per_mm", {{"x", p.score_per_mm.x()}, {"y", p.score_per_mm.y()}}}});
  }
  for (const auto& s : map.surfaces) {
    surfaces.push_back({{"surface", s.surface}, {"part", map.parts[static_cast<std::size_t>(s.part)].id}, {"sensitivity", s.sensitivity},
                        {"features", features(s.features)}});
  }
  for (const auto& c : map.contacts) {
    contacts.push_back({{"parts", {map.parts[static_cast<std::size_t>(c.part_a)].id, map.parts[static_cast<std::size_t>(c.part_b)].id}},
                        {"in_contact", c.in_contact}, {"sensitivity", c.sensitivity}, {"features", features(c.features)}});
  }
  return {{"score", map.score.score}, {"score_name", map.score_name}, {"log_q", map.score.log_q}, {"base", map.score.base}, {"log_det", map.score.log_det}, {"delta", map.delta},
          {"feasible", map.score.feasible}, {"status", status(map.score)}, {"out_of_domain", map.score.out_of_domain}, {"parts", parts}, {"surfaces", surfaces}, {"contacts", contacts}};
}

}  // namespace feasiflow::analysis
