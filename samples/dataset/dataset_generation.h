// generate_dataset: a labelled data set like the paper's, written in the data set format of
// docs/design.md: <out>/parts/ (the catalog's meshes and catalog.json), <out>/<id>/assembly.json (design + planner label),
// <out>/manifest.csv (id,n_parts,feasible,n_sequences,split) and <out>/dataset.json (generator
// version, seed, options, robot config).
//
// Matched pairs (the default, generator version 2): designs come in pairs <id>-0, <id>-1 — two
// variants of one random design (the design itself, or one part moved a few mm in the table plane)
// that the planner labels differently and whose count statistics are equal — so that the two
// classes share their parts, counts, contact totals and sizes and no simple statistic of a design
// predicts its label (the difficulty report measures it). Splits per
// part count are made of whole pairs: test and val each take round(fraction·pairs) pairs, both
// halves; the other pairs give train their feasible half, the infeasible half is "unused".
//
// Unpaired (version 1, the earlier data sets): every design is random. Of the smaller class (m
// designs), test and val each take round(fraction·m) feasible and as many infeasible designs; the
// remaining feasible ones are train, the remaining infeasible ones "unused". In both, designs the
// planner could not decide are "unused".
//
// Deterministic: a job (design or pair) i comes from a seed derived from (seed, part count, i)
// alone, so the output is byte-identical at any thread count. Interruptible: each assembly folder
// appears by an atomic rename once complete; a rerun with the same options keeps the complete jobs
// and makes the rest.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "common/part_types.h"
#include "geometry/surface_contacts.h"
#include "graph/planner/robot_config.h"
#include "samples/generator/assembly_generator.h"

namespace feasiflow::samples {

struct DatasetOptions {
  std::vector<int> part_counts = {5, 6};
  std::vector<int> counts = {100, 100};  // designs per part count (same order)
  std::uint64_t seed = 1;
  int threads = 0;                       // 0: all cores
  double val_fraction = 0.25;
  double test_fraction = 0.25;
  graph::RobotConfig robot;
  geometry::ContactOptions contact;      // what the planner counts as touching (dataset.json "contact" when not the default)
  GeneratorOptions generator;
  // Designs of this catalog, composed by the catalog generator (samples/generator/catalog_generator.h,
  // version 3), its meshes copied into <out>/parts; none: the built-in catalog and generator. Set
  // it with use_catalog, which makes its fastening types the robot's bracket_types.
  std::optional<common::PartCatalog> catalog;
  bool matched_pairs = true;
  std::vector<double> pair_moves_mm = {5, 10, 20};  // the moves a pair's second design may differ by
  int pair_attempts = 20;                           // random designs drawn per pair before giving up
};

// Makes options compose designs of catalog, the robot fastening with its connectors and fasteners.
void use_catalog(DatasetOptions& options, common::PartCatalog catalog);

struct DatasetSummary {
  struct PerPartCount {
    int n_parts = 0, designs = 0, feasible = 0, infeasible = 0, unknown = 0, reused = 0;
    int unpaired = 0;  // pair jobs that found no matched pair (they yield no design)
  };
  std::vector<PerPartCount> per_part_count;
  double seconds = 0.0;
};

// Writes the data set into out (created if needed). progress(done, total) counts designs and is
// called after each design or pair, from any thread. Throws InputError when out holds a data set made with other options,
// or when another process is generating into out (common::FolderLock).
DatasetSummary generate_dataset(const DatasetOptions& options, const std::filesystem::path& out,
                                const std::function<void(std::size_t, std::size_t)>& progress = {});

// A data set made by several processes (MPI ranks) into one folder: the jobs (a design, or a pair)
// are numbered in generate_dataset's order; rank r of `ranks` makes jobs r, r + ranks, … (the part
// counts' jobs interleaved, so that every rank gets as many costly ones) with no manifest, keeping a
// job already complete; then one process runs generate_dataset, which finds every job done and
// writes the data set one process would have written.
void generate_dataset_share(const DatasetOptions& options, const std::filesystem::path& out, int rank, int ranks,
                            const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace feasiflow::samples
