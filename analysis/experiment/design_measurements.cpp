#include "analysis/experiment/design_measurements.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "analysis/model/near_miss_background.h"
#include "samples/dataset/design_statistics.h"

namespace feasiflow::analysis {

namespace {

nlohmann::json doubles_to_json(const double* values, std::size_t count) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(values);
  return nlohmann::json::binary(std::vector<std::uint8_t>(bytes, bytes + count * sizeof(double)));
}

std::vector<double> doubles_from_json(const nlohmann::json& j) {
  const auto& binary = j.get_binary();
  if (binary.size() % sizeof(double) != 0) throw std::runtime_error("design measurements: a value block of " + std::to_string(binary.size()) + " bytes");
  std::vector<double> out(binary.size() / sizeof(double));
  if (!binary.empty()) std::memcpy(out.data(), binary.data(), binary.size());
  return out;
}

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

nlohmann::json matrix_to_json(const Eigen::MatrixXd& m) {
  const RowMajor r = m;
  return {{"cols", m.cols()}, {"values", doubles_to_json(r.data(), static_cast<std::size_t>(r.size()))}};
}

Eigen::MatrixXd matrix_from_json(const nlohmann::json& j, std::size_t rows) {
  const auto cols = j.at("cols").get<Eigen::Index>();
  const std::vector<double> values = doubles_from_json(j.at("values"));
  if (cols < 0 || values.size() != rows * static_cast<std::size_t>(cols)) throw std::runtime_error("design measurements: a matrix of the wrong size");
  return Eigen::Map<const RowMajor>(values.data(), static_cast<Eigen::Index>(rows), cols);
}

// The rows of blocks' matrices stacked (each block's columns must agree, or a block has no rows).
Eigen::MatrixXd stack(const std::vector<const Eigen::MatrixXd*>& blocks) {
  Eigen::Index rows = 0, cols = 0;
  for (const Eigen::MatrixXd* b : blocks) {
    rows += b->rows();
    if (b->rows() > 0) cols = b->cols();
  }
  Eigen::MatrixXd out(rows, cols);
  Eigen::Index at = 0;
  for (const Eigen::MatrixXd* b : blocks) {
    if (b->rows() == 0) continue;
    if (b->cols() != cols) throw std::runtime_error("design measurements: blocks of different widths");
    out.middleRows(at, b->rows()) = *b;
    at += b->rows();
  }
  return out;
}

}  // namespace

DesignMeasurements measure_designs(const std::vector<const FeasibilityModel*>& models, const std::vector<samples::LoadedAssembly>& designs,
                                   const graph::RobotConfig& robot, const common::PartCatalog& catalog, bool full, int background_variants,
                                   const geometry::GeometryOptions& geometry) {
  if (models.empty()) throw std::invalid_argument("measure_designs: no models");
  DesignMeasurements m;
  std::vector<graph::GraceGraph> graphs;
  std::vector<std::string> ids;
  std::vector<const geometry::Assembly*> assemblies;
  for (const auto& d : designs) {
    m.rows.push_back(d.row);
    graphs.push_back(d.graph);
    ids.push_back(d.row.id);
    assemblies.push_back(&d.assembly);
  }
  const graph::GraceModel& encoder = models.front()->encoder;
  m.embeddings = encoder.embed(graphs);
  if (background_variants > 0) m.background = near_miss_embeddings(encoder, assemblies, background_variants, robot.touch_tolerance_mm, geometry);
  if (!full) {
    m.statistics.resize(static_cast<Eigen::Index>(designs.size()), 0);
    return m;
  }
  for (const FeasibilityModel* model : models) {
    std::vector<double> scores;
    for (const FeasibilityScore& s : model->score(graphs, ids)) scores.push_back(s.score);
    m.model_scores.push_back(std::move(scores));
  }
  for (const auto& g : graphs) m.sequencing.push_back(encoder.sequence(g).feasibility_score);
  m.statistics = samples::design_statistics(assemblies, robot, catalog);
  return m;
}

DesignMeasurements join_measurements(const std::vector<DesignMeasurements>& blocks) {
  DesignMeasurements out;
  std::vector<const Eigen::MatrixXd*> embeddings, background, statistics;
  for (const DesignMeasurements& b : blocks) {
    out.rows.insert(out.rows.end(), b.rows.begin(), b.rows.end());
    embeddings.push_back(&b.embeddings);
    background.push_back(&b.background);
    statistics.push_back(&b.statistics);
    if (out.model_scores.size() < b.model_scores.size()) out.model_scores.resize(b.model_scores.size());
    for (std::size_t k = 0; k < b.model_scores.size(); ++k) out.model_scores[k].insert(out.model_scores[k].end(), b.model_scores[k].begin(), b.model_scores[k].end());
    out.sequencing.insert(out.sequencing.end(), b.sequencing.begin(), b.sequencing.end());
  }
  out.embeddings = stack(embeddings);
  out.background = stack(background);
  out.statistics = stack(statistics);
  return out;
}

std::string measurements_to_bytes(const DesignMeasurements& m) {
  nlohmann::json rows = nlohmann::json::array(), model_scores = nlohmann::json::array();
  for (const auto& r : m.rows) rows.push_back({r.id, r.n_parts, r.feasible, r.n_sequences, r.split});
  for (const auto& q : m.model_scores) model_scores.push_back(doubles_to_json(q.data(), q.size()));
  const nlohmann::json doc = {{"rows", rows},
                              {"embeddings", matrix_to_json(m.embeddings)},
                              {"background", matrix_to_json(m.background)},
                              {"model_scores", model_scores},
                              {"sequencing", doubles_to_json(m.sequencing.data(), m.sequencing.size())},
                              {"statistics", matrix_to_json(m.statistics)}};
  const std::vector<std::uint8_t> cbor = nlohmann::json::to_cbor(doc);
  return {cbor.begin(), cbor.end()};
}

DesignMeasurements measurements_from_bytes(const std::string& bytes) {
  try {
    const nlohmann::json doc = nlohmann::json::from_cbor(bytes);
    DesignMeasurements m;
    for (const auto& r : doc.at("rows")) {
      m.rows.push_back({r.at(0).get<std::string>(), r.at(1).get<int>(), r.at(2).get<std::string>(), r.at(3).get<int>(), r.at(4).get<std::string>()});
    }
    m.embeddings = matrix_from_json(doc.at("embeddings"), m.rows.size());
    const auto& background = doc.at("background");
    const std::size_t background_rows = doubles_from_json(background.at("values")).size() / std::max<std::size_t>(1, background.at("cols").get<std::size_t>());
    m.background = matrix_from_json(background, background_rows);
    for (const auto& q : doc.at("model_scores")) m.model_scores.push_back(doubles_from_json(q));
    m.sequencing = doubles_from_json(doc.at("sequencing"));
    m.statistics = matrix_from_json(doc.at("statistics"), m.rows.size());
    bool sizes_agree = m.sequencing.empty() || m.sequencing.size() == m.rows.size();
    for (const auto& q : m.model_scores) sizes_agree = sizes_agree && q.size() == m.rows.size();
    if (!sizes_agree) throw std::runtime_error("design measurements: scores of a different number of designs than the block's");
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("design measurements: ") + e.what());
  }
}

}  // namespace feasiflow::analysis
