#include "samples/generator/part_moves.h"
#include "samples/dataset/dataset_generation.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <optional>
#include <random>

#include "common/atomic_file.h"
#include "common/folder_lock.h"
#include "common/input_error.h"
#include "common/json_file.h"
#include "geometry/assembly_checks.h"
#include "geometry/assembly_geometry.h"
#include "geometry/load_mesh.h"
#include "geometry/write_obj.h"
#include "graph/planner/assembly_planner.h"
#include "samples/catalog/part_catalog.h"
#include "samples/dataset/design_statistics.h"
#include "samples/generator/catalog_generator.h"

namespace feasiflow::samples {

namespace {

using nlohmann::json;

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// One unit of work: a design (unpaired) or a matched pair (ids[0] the random design, ids[1] its
// changed copy).
struct Job {
  int n_parts;
  std::vector<std::string> ids;
  std::uint64_t seed;
};

struct Outcome {
  graph::PlanStatus verdict = graph::PlanStatus::unknown;
  std::size_t n_sequences = 0;
  bool reused = false;
};

json options_json(const DatasetOptions& o) {
  const GeneratorOptions& g = o.generator;
  json doc = {{"generator_version", o.catalog ? kCatalogGeneratorVersion : o.matched_pairs ? kMatchedPairsVersion : kGeneratorVersion},
          {"seed", o.seed},
          {"part_counts", o.part_counts},
          {"counts", o.counts},
          {"val_fraction", o.val_fraction},
          {"test_fraction", o.test_fraction},
          {"robot", graph::robot_config_to_json(o.robot)},
          {"generator",
           {{"bracket_weight", g.bracket_weight},
            {"end_to_side_weight", g.end_to_side_weight},
            {"end_to_end_weight", g.end_to_end_weight},
            {"side_by_side_weight", g.side_by_side_weight},
            {"across_weight", g.across_weight},
            {"near_neighbour_odds", g.near_neighbour_odds},
            {"neighbour_gaps_mm", g.neighbour_gaps_mm}}}};
  const geometry::ContactOptions default_contact;
  if (o.contact.max_gap_mm != default_contact.max_gap_mm || o.contact.max_angle_deg != default_contact.max_angle_deg ||
      o.contact.max_curved_angle_deg != default_contact.max_curved_angle_deg || o.contact.min_area_mm2 != default_contact.min_area_mm2) {
    doc["contact"] = {{"max_gap_mm", o.contact.max_gap_mm}, {"max_angle_deg", o.contact.max_angle_deg},
                      {"max_curved_angle_deg", o.contact.max_curved_angle_deg}, {"min_area_mm2", o.contact.min_area_mm2}};
  }
  if (o.matched_pairs) doc["pairing"] = {{"moves_mm", o.pair_moves_mm}, {"attempts", o.pair_attempts}};
  if (o.catalog) {
    common::PartCatalog described = *o.catalog;
    for (common::PartType& t : described.types) t.mesh = std::filesystem::path(t.mesh).filename().string();
    doc["catalog"] = common::part_catalog_to_json(described);
  }
  return doc;
}

Outcome outcome_of(const geometry::Assembly& a) {
  Outcome o;
  if (a.label) {
    o.verdict = a.label->feasible ? graph::PlanStatus::feasible : graph::PlanStatus::infeasible;
    o.n_sequences = a.label->feasible ? a.label->sequences.size() : 0;
  }
  return o;
}

struct Worker {
  Worker(const graph::RobotConfig& robot, const geometry::ContactOptions& contact)
      : planner(robot), overlaps(robot.touch_tolerance_mm), meshes([&] {
          geometry::GeometryOptions o = geometry::contacts_only();
          o.contact = contact;
          return o;
        }()) {}
  graph::AssemblyPlanner planner;
  geometry::InterpenetrationChecker overlaps;
  geometry::SegmentedMeshCache meshes;
};

// The design with its mesh files in the data set's catalog folder, ready for geometry.
geometry::Assembly with_catalog_meshes(geometry::Assembly assembly, const std::filesystem::path& out) {
  for (auto& part : assembly.parts) part.mesh_file = out / "parts" / std::filesystem::path(part.mesh_ref).filename();
  return assembly;
}

// Where designs come from: the built-in generator, or the catalog generator over the data set's
// catalog (shapes read once from its parts/ folder).
struct Composer {
  const DatasetOptions& options;
  common::PartCatalog catalog;
  std::vector<CatalogPartShape> shapes;  // empty: the built-in generator

  geometry::Assembly operator()(int n_parts, std::uint64_t seed, const std::string& name) const {
    if (shapes.empty()) return generate_assembly(n_parts, seed, name, "../parts", options.generator);
    return generate_catalog_assembly(shapes, catalog.grid_mm, n_parts, seed, name, "../parts", options.generator);
  }
};

// The label the plan gives (none when its search ran out of budget).
std::optional<geometry::AssemblyLabel> label_of(const graph::PlanResult& plan) {
  if (plan.status == graph::PlanStatus::unknown) return std::nullopt;
  geometry::AssemblyLabel label;
  label.feasible = plan.status == graph::PlanStatus::feasible;
  if (label.feasible) {
    label.sequences = plan.sequences;
  } else {
    label.sequences = plan.deepest_partial;
    label.reasons = graph::plan_to_json(plan)["reasons"]["blocked"];
  }
  return label;
}

// Writes the designs of one job, each folder by an atomic rename.
void write_designs(const std::vector<geometry::Assembly>& designs, const std::filesystem::path& out) {
  for (const auto& a : designs) {
    const std::filesystem::path partial = out / (".partial-" + a.name);
    std::filesystem::remove_all(partial);
    std::filesystem::create_directories(partial);
    common::write_file_atomically(partial / "assembly.json", geometry::assembly_to_json(a).dump() + "\n");
    std::filesystem::remove_all(out / a.name);  // a pair half-written by an interrupted run
    std::filesystem::rename(partial, out / a.name);
  }
}

std::vector<Outcome> make_single(const Job& job, const Composer& compose, const std::filesystem::path& out, Worker& worker) {
  geometry::Assembly assembly = compose(job.n_parts, job.seed, job.ids[0]);
  const auto geometry = geometry::derive_assembly_geometry(with_catalog_meshes(assembly, out), worker.meshes);
  if (auto label = label_of(worker.planner.plan(geometry))) assembly.label = std::move(*label);
  write_designs({assembly}, out);
  return {outcome_of(assembly)};
}

// How far apart two designs' statistics are: infinite when a count differs, else the sum of the
// relative differences of the measures (mm, mm²).
double statistics_distance(const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& b, const std::vector<bool>& is_count) {
  double distance = 0.0;
  for (Eigen::Index c = 0; c < a.size(); ++c) {
    if (is_count[static_cast<std::size_t>(c)]) {
      if (std::abs(a(c) - b(c)) > 1e-9) return std::numeric_limits<double>::infinity();
    } else {
      distance += std::abs(a(c) - b(c)) / (std::abs(a(c)) + std::abs(b(c)) + 1.0);
    }
  }
  return distance;
}

// A matched pair: two variants of one random design — the design itself and its one-part moves
// (connected, no interpenetration) — that the planner labels differently, whose count statistics
// (samples/dataset/design_statistics.h: contacts, layers, the planner's blocking counts, …) are
// equal and whose measures (contact areas, sizes) are closest. No statistic then tells the two
// halves apart by more than the few mm of their moves (one each, at most), so none predicts the
// labels. A design without
// such a pair is redrawn (up to pair_attempts times); none: the job yields nothing.
std::vector<Outcome> make_pair(const Job& job, const Composer& compose, const std::filesystem::path& out, Worker& worker) {
  const DatasetOptions& options = compose.options;
  const std::vector<bool> is_count = design_statistic_is_count(compose.catalog);
  // A labelled variant: the move that makes it (the design itself is made again for the chosen
  // pair only) and its statistics. Variants are planned for their verdict only; the two chosen are
  // planned again in full for their labels (sequences, reasons).
  struct Variant {
    int part;
    Eigen::Vector2d translation_mm;
    Eigen::RowVectorXd statistics;
  };
  auto variant_geometry = [&](const geometry::Assembly& base_with_meshes, int part, const Eigen::Vector2d& translation) {
    return geometry::derive_assembly_geometry(part < 0 ? base_with_meshes : geometry::moved(base_with_meshes, part, translation), worker.meshes);
  };
  for (int attempt = 0; attempt < options.pair_attempts; ++attempt) {
    const std::uint64_t seed = mix(job.seed ^ mix(static_cast<std::uint64_t>(attempt)));
    const geometry::Assembly base = compose(job.n_parts, seed, job.ids[0]);
    const geometry::Assembly base_with_meshes = with_catalog_meshes(base, out);
    std::vector<std::pair<int, Eigen::Vector2d>> moves{{-1, Eigen::Vector2d::Zero()}};  // -1: the design as drawn
    for (const auto& move : single_part_moves(static_cast<int>(base.parts.size()), options.pair_moves_mm)) moves.push_back(move);
    std::mt19937_64 rng(seed);
    std::shuffle(moves.begin(), moves.end(), rng);
    std::vector<Variant> variants[2];  // [feasible], in the shuffled order
    for (const auto& [part, translation] : moves) {
      const auto geometry = variant_geometry(base_with_meshes, part, translation);
      if (geometry::contact_components(geometry) != 1 || worker.overlaps.parts_interpenetrate(geometry)) continue;
      const graph::PlanResult plan = worker.planner.plan(geometry, graph::PlanDetail::verdict);
      if (plan.status == graph::PlanStatus::unknown) continue;
      Eigen::RowVectorXd statistics = design_statistics(geometry, plan.blocking, options.robot.touch_tolerance_mm, compose.catalog);
      variants[plan.status == graph::PlanStatus::feasible ? 1 : 0].push_back({part, translation, std::move(statistics)});
    }
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_f = 0, best_i = 0;
    for (std::size_t f = 0; f < variants[1].size(); ++f) {
      for (std::size_t i = 0; i < variants[0].size(); ++i) {
        const double d = statistics_distance(variants[1][f].statistics, variants[0][i].statistics, is_count);
        if (d < best) best = d, best_f = f, best_i = i;
      }
    }
    if (!std::isfinite(best)) continue;
    // Which half is -0 is drawn, so that an id says nothing of the label.
    std::vector<geometry::Assembly> pair;
    for (const Variant* chosen : {&variants[1][best_f], &variants[0][best_i]}) {
      pair.push_back(chosen->part < 0 ? base : geometry::moved(base, chosen->part, chosen->translation_mm));
      pair.back().label = label_of(worker.planner.plan(variant_geometry(base_with_meshes, chosen->part, chosen->translation_mm)));
    }
    if (rng() % 2) std::swap(pair[0], pair[1]);
    pair[0].name = job.ids[0];
    pair[1].name = job.ids[1];
    write_designs(pair, out);
    return {outcome_of(pair[0]), outcome_of(pair[1])};
  }
  return {};
}

// Writes the data set's catalog into parts/: the built-in one, or options.catalog's meshes copied
// under their file names with its catalog.json. Returns the catalog as written there.
common::PartCatalog write_dataset_catalog(const DatasetOptions& options, const std::filesystem::path& parts) {
  if (!options.catalog) {
    write_part_catalog(parts);
    common::PartCatalog builtin = common::builtin_part_catalog();
    builtin.folder = parts;
    return builtin;
  }
  std::filesystem::create_directories(parts);
  common::PartCatalog copied = *options.catalog;
  copied.folder = parts;
  copied.units = "mm";  // meshes in another unit are converted as they are copied
  copied.mesh_scale_to_mm = 1.0;
  for (common::PartType& t : copied.types) {
    const std::filesystem::path from = options.catalog->mesh_file(t);
    t.mesh = dataset_mesh_name(*options.catalog, t);
    if (options.catalog->mesh_scale_to_mm != 1.0) {
      geometry::TriangleMesh mesh = geometry::load_mesh(from);
      mesh.vertices_mm *= options.catalog->mesh_scale_to_mm;
      geometry::write_obj(mesh, parts / t.mesh, "feasiflow: " + from.filename().string() + " in mm (catalog units: " + options.catalog->units + ")");
    } else if (std::filesystem::weakly_canonical(from) != std::filesystem::weakly_canonical(parts / t.mesh)) {
      std::ifstream in(from, std::ios::binary);
      if (!in) throw common::InputError(from.string(), "", "cannot read the catalog's mesh");
      common::write_file_atomically(parts / t.mesh, std::string(std::istreambuf_iterator<char>(in), {}));
    }
  }
  common::write_file_atomically(parts / "catalog.json", common::part_catalog_to_json(copied).dump(2) + "\n");
  return copied;
}

}  // namespace

void use_catalog(DatasetOptions& options, common::PartCatalog catalog) {
  options.robot.bracket_types = catalog.fastening_names();
  options.robot.general.fastener_types = catalog.fastening_names();
  options.catalog = std::move(catalog);
}

namespace {

// The folder made ready for jobs: dataset.json written (or checked against the options), the
// catalog in parts/; clean_partials removes what an interrupted run left half-written (not while
// other ranks are writing).
Composer prepare_folder(const DatasetOptions& options, const std::filesystem::path& out, bool clean_partials) {
  if (options.part_counts.size() != options.counts.size() || options.part_counts.empty()) {
    throw common::InputError(out.string(), "counts", "one count per part count is needed");
  }
  // The catalog's shapes, and a design of each part count composed from them, before anything is
  // written: a catalog that makes no designs (meshes in metres, too few sides to mate) leaves no
  // folder behind.
  if (options.catalog) {
    const std::vector<CatalogPartShape> trial = catalog_part_shapes(*options.catalog);
    for (int n : options.part_counts) generate_catalog_assembly(trial, options.catalog->grid_mm, n, options.seed, "trial", "../parts", options.generator);
  }
  std::filesystem::create_directories(out);
  const std::filesystem::path description = out / "dataset.json";
  const json wanted = options_json(options);
  if (std::filesystem::exists(description)) {
    if (common::read_json_file(description, "a data set description") != wanted) {
      throw common::InputError(description.string(), "", "the folder holds a data set made with other options "
                                                           "(use another folder, or remove this one)");
    }
  } else {
    common::write_file_atomically(description, wanted.dump(2) + "\n");
  }
  common::PartCatalog catalog = write_dataset_catalog(options, out / "parts");
  // The designs' shapes from the meshes as the data set holds them (in mm).
  std::vector<CatalogPartShape> shapes = options.catalog ? catalog_part_shapes(catalog) : std::vector<CatalogPartShape>{};
  if (clean_partials) {
    for (const auto& entry : std::filesystem::directory_iterator(out)) {
      if (entry.path().filename().string().rfind(".partial-", 0) == 0) std::filesystem::remove_all(entry.path());
    }
  }
  return {options, std::move(catalog), std::move(shapes)};
}

std::vector<Job> make_jobs(const DatasetOptions& options) {
  std::vector<Job> jobs;
  for (std::size_t k = 0; k < options.part_counts.size(); ++k) {
    const int units = options.matched_pairs ? (options.counts[k] + 1) / 2 : options.counts[k];
    for (int i = 0; i < units; ++i) {
      char id[32];
      std::snprintf(id, sizeof id, "a%d-%06d", options.part_counts[k], i);
      const std::uint64_t seed = mix(mix(options.seed) ^ mix(static_cast<std::uint64_t>(options.part_counts[k]) << 32 | static_cast<std::uint64_t>(i)));
      if (options.matched_pairs) {
        jobs.push_back({options.part_counts[k], {std::string(id) + "-0", std::string(id) + "-1"}, seed});
      } else {
        jobs.push_back({options.part_counts[k], {id}, seed});
      }
    }
  }
  return jobs;
}

// A pair job that found no pair leaves this mark, so that a resumed run or the last pass after
// other ranks' shares knows it is done; generate_dataset removes the marks with the manifest written.
constexpr const char* kUnpairedFolder = ".unpaired";
std::filesystem::path unpaired_mark(const std::filesystem::path& out, const Job& job) { return out / kUnpairedFolder / job.ids[0]; }

// Runs the jobs of the given indices on the options' threads: a job already complete (its designs
// there, or its unpaired mark) is read back, the others made. Returns one outcome list per index.
std::vector<std::vector<Outcome>> run_jobs(const Composer& compose, const std::vector<Job>& jobs, const std::vector<std::size_t>& which,
                                           const std::filesystem::path& out,
                                           const std::function<void(std::size_t, std::size_t)>& progress) {
  const DatasetOptions& options = compose.options;
  std::vector<std::vector<Outcome>> outcomes(which.size());
  std::size_t designs = 0;
  for (std::size_t j : which) designs += jobs[j].ids.size();
  std::atomic<std::size_t> done{0};
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  tbb::enumerable_thread_specific<std::unique_ptr<Worker>> workers;
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, which.size(), [&](std::size_t k) {
      const std::size_t j = which[k];
      std::vector<Outcome>& mine = outcomes[k];
      const bool complete = std::all_of(jobs[j].ids.begin(), jobs[j].ids.end(),
                                        [&](const std::string& id) { return std::filesystem::exists(out / id / "assembly.json"); });
      if (complete) {
        for (const std::string& id : jobs[j].ids) {
          mine.push_back(outcome_of(geometry::read_assembly(out / id / "assembly.json")));
          mine.back().reused = true;
        }
      } else if (!std::filesystem::exists(unpaired_mark(out, jobs[j]))) {
        auto& worker = workers.local();
        if (!worker) worker = std::make_unique<Worker>(options.robot, options.contact);
        mine = options.matched_pairs ? make_pair(jobs[j], compose, out, *worker) : make_single(jobs[j], compose, out, *worker);
        if (mine.empty()) {
          std::filesystem::create_directories(out / kUnpairedFolder);
          common::write_file_atomically(unpaired_mark(out, jobs[j]), "");
        }
      }
      const std::size_t now = done += jobs[j].ids.size();
      if (progress) progress(now, designs);
    });
  });
  return outcomes;
}

}  // namespace

void generate_dataset_share(const DatasetOptions& options, const std::filesystem::path& out, int rank, int ranks,
                            const std::function<void(std::size_t, std::size_t)>& progress) {
  if (ranks < 1 || rank < 0 || rank >= ranks) throw std::invalid_argument("generate_dataset_share: rank outside [0, ranks)");
  const std::vector<Job> jobs = make_jobs(options);
  std::vector<std::size_t> mine;
  for (std::size_t j = static_cast<std::size_t>(rank); j < jobs.size(); j += static_cast<std::size_t>(ranks)) mine.push_back(j);
  run_jobs(prepare_folder(options, out, false), jobs, mine, out, progress);
}

DatasetSummary generate_dataset(const DatasetOptions& options, const std::filesystem::path& out,
                                const std::function<void(std::size_t, std::size_t)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  // Alone in the folder: it removes half-written designs as an interrupted run's leftovers.
  const common::FolderLock lock(out, "feasiflow generate");
  const Composer compose = prepare_folder(options, out, true);
  const std::vector<Job> jobs = make_jobs(options);
  std::vector<std::size_t> all(jobs.size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  const std::vector<std::vector<Outcome>> outcomes = run_jobs(compose, jobs, all, out, progress);

  // Splits, per part count, from a generator seeded by the data set's seed alone. The units are
  // designs, or pairs (whole pairs go to val and test; train takes the feasible half of its pairs).
  std::vector<std::vector<std::string>> split(jobs.size());
  for (std::size_t j = 0; j < jobs.size(); ++j) split[j].assign(outcomes[j].size(), "unused");
  DatasetSummary summary;
  for (int n_parts : options.part_counts) {
    std::vector<std::size_t> feasible, infeasible, pairs;
    DatasetSummary::PerPartCount row;
    row.n_parts = n_parts;
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      if (jobs[j].n_parts != n_parts) continue;
      row.unpaired += options.matched_pairs && outcomes[j].empty() ? 1 : 0;
      for (const Outcome& o : outcomes[j]) {
        ++row.designs;
        row.reused += o.reused ? 1 : 0;
        row.feasible += o.verdict == graph::PlanStatus::feasible ? 1 : 0;
        row.infeasible += o.verdict == graph::PlanStatus::infeasible ? 1 : 0;
        row.unknown += o.verdict == graph::PlanStatus::unknown ? 1 : 0;
      }
      if (options.matched_pairs) {
        if (!outcomes[j].empty()) pairs.push_back(j);
      } else if (outcomes[j][0].verdict == graph::PlanStatus::feasible) {
        feasible.push_back(j);
      } else if (outcomes[j][0].verdict == graph::PlanStatus::infeasible) {
        infeasible.push_back(j);
      }
    }
    summary.per_part_count.push_back(row);
    std::mt19937_64 rng(mix(options.seed ^ static_cast<std::uint64_t>(n_parts)));
    // test and val sizes for m units (per class: designs, or pairs).
    auto sizes = [&](std::size_t m) {
      const auto n_test = static_cast<std::size_t>(std::lround(options.test_fraction * static_cast<double>(m)));
      return std::make_pair(n_test, std::min(m - n_test, static_cast<std::size_t>(std::lround(options.val_fraction * static_cast<double>(m)))));
    };
    if (options.matched_pairs) {
      std::shuffle(pairs.begin(), pairs.end(), rng);
      const std::size_t m = pairs.size();
      const auto [n_test, n_val] = sizes(m);
      for (std::size_t i = 0; i < m; ++i) {
        const std::size_t j = pairs[i];
        for (std::size_t d = 0; d < outcomes[j].size(); ++d) {
          if (i < n_test) split[j][d] = "test";
          else if (i < n_test + n_val) split[j][d] = "val";
          else if (outcomes[j][d].verdict == graph::PlanStatus::feasible) split[j][d] = "train";
        }
      }
      continue;
    }
    std::shuffle(feasible.begin(), feasible.end(), rng);
    std::shuffle(infeasible.begin(), infeasible.end(), rng);
    const auto [n_test, n_val] = sizes(std::min(feasible.size(), infeasible.size()));
    for (std::size_t i = 0; i < feasible.size(); ++i) split[feasible[i]][0] = i < n_test ? "test" : i < n_test + n_val ? "val" : "train";
    for (std::size_t i = 0; i < n_test + n_val; ++i) split[infeasible[i]][0] = i < n_test ? "test" : "val";
  }

  std::string manifest = "id,n_parts,feasible,n_sequences,split\n";
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    for (std::size_t d = 0; d < outcomes[j].size(); ++d) {
      const Outcome& o = outcomes[j][d];
      const char* verdict = o.verdict == graph::PlanStatus::feasible ? "true" : o.verdict == graph::PlanStatus::infeasible ? "false" : "unknown";
      manifest += jobs[j].ids[d] + "," + std::to_string(jobs[j].n_parts) + "," + verdict + "," + std::to_string(o.n_sequences) + "," +
                  split[j][d] + "\n";
    }
  }
  common::write_file_atomically(out / "manifest.csv", manifest);
  std::filesystem::remove_all(out / kUnpairedFolder);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace feasiflow::samples
