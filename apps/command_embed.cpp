// embed: the GRACE embeddings of a data set's designs, as CSV or NumPy.
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>

#include "apps/commands.h"
#include "apps/geometry_options.h"
#include "apps/mpi_world.h"
#include "apps/progress.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#include "graph/encoder/grace_model.h"
#include "samples/dataset/dataset_reading.h"

namespace feasiflow::apps {

namespace {

// NumPy .npy (format 1.0, little-endian float64, C order) of an N×D matrix.
std::string npy(const Eigen::MatrixXd& m) {
  std::string header = fmt::format("{{'descr': '<f8', 'fortran_order': False, 'shape': ({}, {}), }}", m.rows(), m.cols());
  header.append(64 - (10 + header.size() + 1) % 64, ' ');
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  out += header;
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major = m;
  out.append(reinterpret_cast<const char*>(row_major.data()), static_cast<std::size_t>(row_major.size()) * sizeof(double));
  return out;
}

}  // namespace

Command add_embed_command(CLI::App& app) {
  struct Options {
    std::string data, model, out, split;
    geometry::GeometryOptions geometry;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("embed", "Embed a data set's assemblies with a trained GRACE model: one row per assembly of the "
                                              "model's embedding of the unplaced graph (94 values, 188 for surface_messages_spread, 376 for "
                                              "surface_messages_extremes).");
  sub->add_option("--data", o->data, "data set folder (manifest.csv)")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--model", o->model, "GRACE model folder")->required();
  sub->add_option("--out", o->out, "output: FILE.csv (id, n_parts, feasible, split, e0…) or FILE.npy (with FILE.ids.csv)")->required();
  sub->add_option("--split", o->split, "only this split (default: all)")->check(CLI::IsMember({"train", "val", "test", "unused"}));
  add_geometry_options(sub, o->geometry, true);
  return {sub, [o] {
            const std::filesystem::path out(o->out);
            if (out.extension() != ".csv" && out.extension() != ".npy") {
              throw common::InputError(o->out, "--out", "the output must end in .csv or .npy");
            }
            // Under mpirun each rank embeds its block of the manifest's rows (whole encoder passes,
            // so the numbers are those of one process); rank 0 writes the file.
            const std::vector<samples::ManifestRow> rows = samples::manifest_rows(o->data, o->split, false);
            std::size_t embedded = 0;
            Eigen::Index columns = 0;
            const auto work = [&](const RankShare share) {
              const graph::GraceModel model = graph::GraceModel::load(o->model);
              const std::vector<samples::ManifestRow> mine(rows.begin() + static_cast<std::ptrdiff_t>(share.begin),
                                                           rows.begin() + static_cast<std::ptrdiff_t>(share.end));
              std::unique_ptr<Progress> progress;
              const auto loaded = samples::load_rows(o->data, mine, [&](std::size_t, std::size_t total) {
                if (!progress) progress = std::make_unique<Progress>("loading " + (o->split.empty() ? std::string("assemblies") : o->split), total);
                progress->step();
              }, o->geometry);
              progress.reset();
              std::vector<graph::GraceGraph> graphs;
              for (const auto& a : loaded) graphs.push_back(a.graph);
              const Eigen::MatrixXd e = model.embed(graphs);
              std::string ids, csv;
              for (std::size_t i = 0; i < loaded.size(); ++i) {
                const std::string row = fmt::format("{},{},{},{}", loaded[i].row.id, loaded[i].row.n_parts, loaded[i].row.feasible, loaded[i].row.split);
                ids += row + "\n";
                csv += row;
                for (Eigen::Index c = 0; c < e.cols(); ++c) csv += fmt::format(",{:.9g}", e(static_cast<Eigen::Index>(i), c));
                csv += "\n";
              }
              const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major = e;
              const auto* bytes = reinterpret_cast<const std::uint8_t*>(row_major.data());
              const nlohmann::json part{{"ids", ids}, {"csv", csv}, {"columns", model.embedding_dim()},
                                        {"values", nlohmann::json::binary(std::vector<std::uint8_t>(bytes, bytes + row_major.size() * sizeof(double)))}};
              const std::vector<std::uint8_t> cbor = nlohmann::json::to_cbor(part);
              return std::string(cbor.begin(), cbor.end());
            };
            const auto finish = [&](const std::vector<std::string>& ranks) {
              std::string ids = "id,n_parts,feasible,split\n", csv = "id,n_parts,feasible,split";
              std::vector<double> values;
              for (const std::string& bytes : ranks) {
                const nlohmann::json part = nlohmann::json::from_cbor(bytes);
                columns = part.at("columns").get<Eigen::Index>();
                ids += part.at("ids").get<std::string>();
                const auto& binary = part.at("values").get_binary();
                const std::size_t at = values.size();
                values.resize(at + binary.size() / sizeof(double));
                std::memcpy(values.data() + at, binary.data(), binary.size());
              }
              for (Eigen::Index c = 0; c < columns; ++c) csv += ",e" + std::to_string(c);
              csv += "\n";
              for (const std::string& bytes : ranks) csv += nlohmann::json::from_cbor(bytes).at("csv").get<std::string>();
              embedded = values.size() / static_cast<std::size_t>(std::max<Eigen::Index>(1, columns));
              if (out.extension() == ".npy") {
                const Eigen::MatrixXd e = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
                    values.data(), static_cast<Eigen::Index>(embedded), columns);
                common::write_file_atomically(out, npy(e));
                common::write_file_atomically(out.string() + ".ids.csv", ids);
              } else {
                common::write_file_atomically(out, csv);
              }
              return 0;
            };
            const int code = run_across_ranks(rows.size(), graph::kEmbeddingBatchDesigns, work, finish);
            if (MpiWorld::get().is_root()) spdlog::info("embedded {} assemblies ({} values each) into {}", embedded, columns, o->out);
            return code;
          }};
}

}  // namespace feasiflow::apps
