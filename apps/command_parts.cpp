#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <vector>

#include "apps/commands.h"
#include "apps/number_checks.h"
#include "common/input_error.h"
#include "common/staged_folder.h"
#include "samples/catalog/part_catalog.h"
#include "samples/generator/catalog_check.h"

namespace feasiflow::apps {

namespace {

struct PartsOptions {
  std::string out, catalog = samples::shipped_catalog_names().front();
  bool update = false;
  std::string check_catalog;
  std::vector<int> check_parts{5, 6};
  int check_designs = 10;
};

int check_catalog_command(const PartsOptions& o) {
  const common::PartCatalog catalog = common::read_part_catalog(o.check_catalog);
  const samples::CatalogCheck check = samples::check_catalog(catalog, o.check_parts, o.check_designs);
  std::cout << fmt::format("catalog {} ({}): {} types, meshes in {}, grid {} mm\n", catalog.name, o.check_catalog, catalog.types.size(), catalog.units,
                           catalog.grid_mm);
  for (const samples::CatalogPartShape& s : check.shapes) {
    const Eigen::Vector3d size = s.box.sizes();
    const auto flat = std::count_if(s.side_coverage.begin(), s.side_coverage.end(), [](double c) { return c >= 0.5; });
    std::cout << fmt::format("  {:<20} {:<10} {:.4g} × {:.4g} × {:.4g} mm, {} of 6 box sides flat\n", s.type, common::to_string(s.role), size.x(),
                             size.y(), size.z(), flat);
  }
  for (const auto& c : check.compositions) {
    std::cout << fmt::format("  designs of {} parts: {} of {} composed, {} of them hold together\n", c.n_parts, c.composed, c.tried, c.connected);
  }
  for (const std::string& problem : check.problems) std::cout << "  problem: " << problem << "\n";
  if (!check.problems.empty()) throw common::InputError(o.check_catalog, "", check.problems.front());
  std::cout << "usable: generate --catalog " << o.check_catalog << " makes data sets of it\n";
  return 0;
}

}  // namespace

Command add_parts_command(CLI::App& app) {
  auto o = std::make_shared<PartsOptions>();
  CLI::App* sub = app.add_subcommand(
      "parts", "Write a shipped part catalog, its meshes (OBJ, mm, frames in samples/catalog/part_catalog.h) and its catalog.json, "
               "into a new or empty folder (or one that holds an earlier such catalog and nothing else).");
  sub->add_option("--out", o->out, "folder to write the files into (created if needed)");
  sub->add_option("--catalog", o->catalog, "which shipped catalog")->check(CLI::IsMember(samples::shipped_catalog_names()))->capture_default_str();
  sub->add_flag("--update", o->update, "rewrite the catalog's files in a folder that holds its catalog.json among other files (a sample folder)");
  // parts check CATALOG: a catalog of one's own parts measured and tried before a data set is made.
  CLI::App* check = sub->add_subcommand("check", "Check a catalog of your own parts: each type's size and flat sides as the generator "
                                                 "measures them, and whether designs of it compose and hold together. Exit 0: usable, 2: not (why, named).");
  check->add_option("catalog", o->check_catalog, "catalog.json")->required();
  check->add_option("--parts", o->check_parts, "part counts to compose (default 5,6)")->delimiter(',')->check(whole_int(1, 12));
  check->add_option("--designs", o->check_designs, "designs to try per part count")->check(whole_int(1, 1000))->capture_default_str();
  sub->require_subcommand(0, 1);
  return {sub, [o, check] {
            if (check->parsed()) return check_catalog_command(*o);
            if (o->out.empty()) throw common::InputError("parts", "--out", "is required (or: parts check CATALOG)");
            const std::filesystem::path target(o->out);
            if (o->update) {
              if (!std::filesystem::exists(target / "catalog.json")) {
                throw common::InputError(o->out, "--update", "holds no catalog.json to update");
              }
              for (const auto& file : samples::write_shipped_catalog(o->catalog, target)) spdlog::info("wrote {}", file.string());
              return 0;
            }
            // Written whole, then put in place: an earlier catalog folder is replaced only when it
            // holds nothing but the files written now.
            common::StagedFolder staged(target, "catalog.json", "--out", "feasiflow parts catalog");
            std::set<std::string> names;
            for (const auto& file : samples::write_shipped_catalog(o->catalog, staged.path())) names.insert(file.filename().string());
            if (std::filesystem::exists(target)) {
              for (const auto& entry : std::filesystem::directory_iterator(target)) {
                if (!names.count(entry.path().filename().string())) {
                  throw common::InputError(o->out, "--out", "holds " + entry.path().filename().string() +
                                                                ", which is no file of the catalog: give a new or empty folder (or --update)");
                }
              }
            }
            staged.commit();
            for (const std::string& name : names) spdlog::info("wrote {}", (target / name).string());
            return 0;
          }};
}

}  // namespace feasiflow::apps
