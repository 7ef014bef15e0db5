// train-grace, sequence and embed: the GRACE encoder's commands.
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/geometry_options.h"
#include "apps/mpi_world.h"
#include "apps/number_checks.h"
#include "apps/progress.h"
#include "apps/switch_option.h"
#include "common/atomic_file.h"
#include "common/distributed/training_group.h"
#include "common/input_error.h"
#include "common/output_schema.h"
#include "geometry/assembly.h"
#include "graph/encoder/grace_model.h"
#include "samples/dataset/dataset_reading.h"

namespace feasiflow::apps {

namespace {

using samples::LoadedAssembly;

std::vector<graph::GraceTrainingAssembly> training_set(const std::vector<LoadedAssembly>& loaded) {
  std::vector<graph::GraceTrainingAssembly> out;
  for (const auto& a : loaded) {
    if (a.assembly.label && a.assembly.label->feasible) out.push_back({a.row.id, a.graph, a.assembly.label->sequences});
  }
  return out;
}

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

Command add_train_grace_command(CLI::App& app) {
  struct Options {
    std::string data, out, embedding = graph::to_string(graph::GraceTrainingOptions().embedding);
    graph::GraceTrainingOptions training;
    int threads = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("train-grace", "Train the GRACE encoder on the feasible sequences of a data set's train split "
                                                    "(early stopping on the val split's step accuracy).");
  sub->add_option("--data", o->data, "data set folder (manifest.csv)")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--out", o->out, "model folder to write (model.json, grace.pt)")->required();
  sub->add_option("--epochs", o->training.epochs, "most epochs")->check(whole_int(1))->capture_default_str();
  sub->add_option("--patience", o->training.patience, "epochs without a better val accuracy before stopping")->check(whole_int(1))->capture_default_str();
  sub->add_option("--batch-size", o->training.batch_size, "states per step")->check(whole_int(1))->capture_default_str();
  sub->add_option("--lr", o->training.learning_rate, "Adam learning rate")->check(positive_real())->capture_default_str();
  sub->add_option("--hidden", o->training.hidden, "hidden channels (part embedding size)")->check(whole_int(1, 4096))->capture_default_str();
  add_switch(sub, "edge-messages", o->training.edge_messages,
             "edge features (distances, contact areas) in the surface layers' messages, not only in their attention", "the reference network");
  sub->add_option("--embedding", o->embedding,
                  "what the model embeds a design as: surface_messages (the mean of the last surface layer's output before its "
                  "instance norm), surface_messages_spread (that mean and the same values' standard deviation over the surfaces), "
                  "surface_messages_extremes (both and the same values' maximum and minimum) "
                  "or part_mean (the reference: the mean of the final part embeddings)")
      ->check(CLI::IsMember(graph::grace_embedding_names()))
      ->capture_default_str();
  sub->add_option("--seed", o->training.seed, "random seed")->check(whole_number(0))->capture_default_str();
  sub->add_option("--threads", o->threads, "LibTorch threads (0: its default)")->check(whole_int(0))->capture_default_str();
  return {sub, [o] {
            graph::GraceModel::check_folder(o->out, "--out");
            graph::set_torch_threads(o->threads);
            // Under mpirun the ranks train data-parallel (each its share of every batch) and rank 0 writes the model.
            const common::TrainingGroup group = launch_training_group();
            o->training.embedding = graph::grace_embedding_from_string(o->embedding);
            o->training.part_types = samples::dataset_catalog(o->data).type_names();
            const auto train = training_set(load_split(o->data, "train", true));
            const auto val = training_set(load_split(o->data, "val", true));
            spdlog::info("training on {} assemblies, validating on {}", train.size(), val.size());
            o->training.on_epoch = [](const graph::GraceEpochReport& r) {
              spdlog::info("epoch {:3d}: train loss {:.4f}, val step accuracy {:.4f}, {:.1f} s{}", r.epoch, r.train_loss,
                           r.val_step_accuracy, r.seconds, r.best ? " (best)" : "");
            };
            o->training.group = &group;
            const graph::GraceModel model = graph::GraceModel::train(train, val, o->training);
            if (group.rank() == 0) {
              model.save(o->out);
              spdlog::info("wrote {}", o->out);
            }
            return 0;
          }};
}

Command add_sequence_command(CLI::App& app) {
  struct Options {
    std::vector<std::string> assemblies;
    std::string model;
    double threshold = -1.0;
    bool json = false;
    geometry::GeometryOptions geometry;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("sequence", "Predict assembly sequences with a trained GRACE model (walk the parts whose "
                                                 "next-part probability exceeds the threshold).");
  sub->add_option("assemblies", o->assemblies, "assembly folders or assembly.json files")->required();
  sub->add_option("--model", o->model, "GRACE model folder")->required();
  sub->add_option("--threshold", o->threshold, "confidence threshold (default: the model's, 0.87)")->check(real_number(0.0, 1.0));
  sub->add_flag("--json", o->json, "print JSON (docs/formats.md, schema feasiflow.sequence): per design its sequences, step probabilities and score");
  add_geometry_options(sub, o->geometry, true);
  return {sub, [o] {
            const graph::GraceModel model = graph::GraceModel::load(o->model);
            nlohmann::json out = nlohmann::json::array();
            const auto loaded = samples::load_assembly_paths(o->assemblies, o->geometry);
            for (std::size_t i = 0; i < loaded.size(); ++i) {
              const samples::LoadedAssembly& a = loaded[i];
              const graph::SequencingResult r = model.sequence(a.graph, o->threshold);
              nlohmann::json sequences = nlohmann::json::array();
              for (const auto& s : r.sequences) {
                sequences.push_back({{"parts", s.parts}, {"step_probabilities", s.step_probabilities}, {"probability", s.probability}});
              }
              out.push_back({{"design", a.row.id}, {"path", o->assemblies[i]}, {"feasibility_score", r.feasibility_score}, {"sequences", sequences}});
              if (!o->json) {
                std::cout << fmt::format("{}: score {:.3f}, {} sequences\n", a.row.id, r.feasibility_score, r.sequences.size());
                for (std::size_t i = 0; i < r.sequences.size() && i < 5; ++i) {
                  std::cout << fmt::format("  {:.3f}  {}\n", r.sequences[i].probability, fmt::join(r.sequences[i].parts, " → "));
                }
              }
            }
            if (o->json) std::cout << common::with_schema("sequence", {{"model", o->model}, {"designs", out}}).dump(2) << "\n";
            return 0;
          }};
}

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
