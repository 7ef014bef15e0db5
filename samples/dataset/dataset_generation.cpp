#include "samples/dataset/dataset_generation.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>

#include "common/atomic_file.h"
#include "common/input_error.h"
#include "geometry/assembly_geometry.h"
#include "graph/planner/assembly_planner.h"
#include "samples/catalog/part_catalog.h"

namespace feasiflow::samples {

namespace {

using nlohmann::json;

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

struct Job {
  int n_parts;
  int index;          // within its part count
  std::string id;
  std::uint64_t seed;
};

enum class Verdict { feasible, infeasible, unknown };

struct Outcome {
  Verdict verdict = Verdict::unknown;
  std::size_t n_sequences = 0;
  bool reused = false;
};

json options_json(const DatasetOptions& o) {
  const GeneratorOptions& g = o.generator;
  return {{"generator_version", kGeneratorVersion},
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
}

Outcome outcome_of(const geometry::Assembly& a) {
  Outcome o;
  if (a.label) {
    o.verdict = a.label->feasible ? Verdict::feasible : Verdict::infeasible;
    o.n_sequences = a.label->feasible ? a.label->sequences.size() : 0;
  }
  return o;
}

struct Worker {
  explicit Worker(const graph::RobotConfig& robot) : planner(robot) {}
  graph::AssemblyPlanner planner;
  geometry::SegmentedMeshCache meshes;
};

Outcome make_design(const Job& job, const DatasetOptions& options, const std::filesystem::path& out, Worker& worker) {
  geometry::Assembly assembly = generate_assembly(job.n_parts, job.seed, job.id, "../parts", options.generator);
  for (auto& part : assembly.parts) part.mesh_file = out / "parts" / (part.type + ".obj");
  geometry::GeometryOptions geometry_options;
  geometry_options.with_distances = false;
  const auto geometry = geometry::derive_assembly_geometry(assembly, geometry_options, &worker.meshes);
  const graph::PlanResult plan = worker.planner.plan(geometry);
  if (plan.status != graph::PlanStatus::unknown) {
    geometry::AssemblyLabel label;
    label.feasible = plan.status == graph::PlanStatus::feasible;
    if (label.feasible) {
      label.sequences = plan.sequences;
    } else {
      label.sequences = plan.deepest_partial;
      label.reasons = graph::plan_to_json(plan)["reasons"]["blocked"];
    }
    assembly.label = label;
  }
  const std::filesystem::path partial = out / (".partial-" + job.id);
  std::filesystem::remove_all(partial);
  std::filesystem::create_directories(partial);
  common::write_file_atomically(partial / "assembly.json", geometry::assembly_to_json(assembly).dump() + "\n");
  std::filesystem::rename(partial, out / job.id);
  return outcome_of(assembly);
}

}  // namespace

DatasetSummary generate_dataset(const DatasetOptions& options, const std::filesystem::path& out,
                                const std::function<void(std::size_t, std::size_t)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (options.part_counts.size() != options.counts.size() || options.part_counts.empty()) {
    throw common::InputError(out.string(), "counts", "one count per part count is needed");
  }
  std::filesystem::create_directories(out);
  const std::filesystem::path description = out / "dataset.json";
  const json wanted = options_json(options);
  if (std::filesystem::exists(description)) {
    std::ifstream in(description);
    json existing;
    try {
      existing = json::parse(in);
    } catch (const json::exception&) {
    }
    if (existing != wanted) {
      throw common::InputError(description.string(), "", "the folder holds a data set made with other options "
                                                           "(use another folder, or remove this one)");
    }
  } else {
    common::write_file_atomically(description, wanted.dump(2) + "\n");
  }
  write_part_catalog(out / "parts");
  for (const auto& entry : std::filesystem::directory_iterator(out)) {
    if (entry.path().filename().string().rfind(".partial-", 0) == 0) std::filesystem::remove_all(entry.path());
  }

  std::vector<Job> jobs;
  for (std::size_t k = 0; k < options.part_counts.size(); ++k) {
    for (int i = 0; i < options.counts[k]; ++i) {
      char id[32];
      std::snprintf(id, sizeof id, "a%d-%06d", options.part_counts[k], i);
      const std::uint64_t seed = mix(mix(options.seed) ^ mix(static_cast<std::uint64_t>(options.part_counts[k]) << 32 | static_cast<std::uint64_t>(i)));
      jobs.push_back({options.part_counts[k], i, id, seed});
    }
  }

  std::vector<Outcome> outcomes(jobs.size());
  std::atomic<std::size_t> done{0};
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  tbb::enumerable_thread_specific<std::unique_ptr<Worker>> workers;
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t j) {
      const std::filesystem::path existing = out / jobs[j].id / "assembly.json";
      if (std::filesystem::exists(existing)) {
        outcomes[j] = outcome_of(geometry::read_assembly(existing));
        outcomes[j].reused = true;
      } else {
        auto& worker = workers.local();
        if (!worker) worker = std::make_unique<Worker>(options.robot);
        outcomes[j] = make_design(jobs[j], options, out, *worker);
      }
      const std::size_t now = ++done;
      if (progress) progress(now, jobs.size());
    });
  });

  // Splits, per part count, from a generator seeded by the data set's seed alone.
  std::vector<std::string> split(jobs.size(), "unused");
  DatasetSummary summary;
  for (int n_parts : options.part_counts) {
    std::vector<std::size_t> feasible, infeasible;
    DatasetSummary::PerPartCount row;
    row.n_parts = n_parts;
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      if (jobs[j].n_parts != n_parts) continue;
      ++row.designs;
      row.reused += outcomes[j].reused ? 1 : 0;
      if (outcomes[j].verdict == Verdict::feasible) feasible.push_back(j);
      else if (outcomes[j].verdict == Verdict::infeasible) infeasible.push_back(j);
      else ++row.unknown;
    }
    row.feasible = static_cast<int>(feasible.size());
    row.infeasible = static_cast<int>(infeasible.size());
    summary.per_part_count.push_back(row);
    std::mt19937_64 rng(mix(options.seed ^ static_cast<std::uint64_t>(n_parts)));
    std::shuffle(feasible.begin(), feasible.end(), rng);
    std::shuffle(infeasible.begin(), infeasible.end(), rng);
    const std::size_t m = std::min(feasible.size(), infeasible.size());
    const auto n_test = static_cast<std::size_t>(std::lround(options.test_fraction * static_cast<double>(m)));
    const auto n_val = std::min(m - n_test, static_cast<std::size_t>(std::lround(options.val_fraction * static_cast<double>(m))));
    for (std::size_t i = 0; i < feasible.size(); ++i) split[feasible[i]] = i < n_test ? "test" : i < n_test + n_val ? "val" : "train";
    for (std::size_t i = 0; i < n_test + n_val; ++i) split[infeasible[i]] = i < n_test ? "test" : "val";
  }

  std::string manifest = "id,n_parts,feasible,n_sequences,split\n";
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const char* verdict = outcomes[j].verdict == Verdict::feasible ? "true" : outcomes[j].verdict == Verdict::infeasible ? "false" : "unknown";
    manifest += jobs[j].id + "," + std::to_string(jobs[j].n_parts) + "," + verdict + "," +
                std::to_string(outcomes[j].n_sequences) + "," + split[j] + "\n";
  }
  common::write_file_atomically(out / "manifest.csv", manifest);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace feasiflow::samples
