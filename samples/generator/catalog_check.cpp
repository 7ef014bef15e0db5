#include "samples/generator/catalog_check.h"

#include <fmt/format.h>

#include <algorithm>

#include "common/input_error.h"
#include "geometry/assembly_checks.h"
#include "geometry/assembly_geometry.h"

namespace feasiflow::samples {

CatalogCheck check_catalog(const common::PartCatalog& catalog, const std::vector<int>& part_counts, int designs) {
  CatalogCheck check;
  check.shapes = catalog_part_shapes(catalog);
  for (const CatalogPartShape& s : check.shapes) {
    const Eigen::Vector3d size = s.box.sizes();
    if (size.maxCoeff() < 1.0) {
      check.problems.push_back(fmt::format("{}: {:.3g} mm at its longest — its mesh is not in millimetres (metres? say \"units\": \"m\" in catalog.json)", s.type, size.maxCoeff()));
    } else if (size.maxCoeff() > 20000.0) {
      check.problems.push_back(fmt::format("{}: {:.3g} m at its longest — its mesh is not in millimetres", s.type, size.maxCoeff() / 1000.0));
    }
    if (*std::max_element(s.side_coverage.begin(), s.side_coverage.end()) < 0.5) {
      check.problems.push_back(s.type + ": no side of its bounding box is half covered by a face — nothing can rest on it");
    }
  }
  geometry::SegmentedMeshCache meshes(geometry::contacts_only());
  for (int n : part_counts) {
    CatalogCheck::Composition c;
    c.n_parts = n;
    for (int seed = 1; seed <= designs; ++seed) {
      ++c.tried;
      try {
        geometry::Assembly a = generate_catalog_assembly(check.shapes, catalog.grid_mm, n, static_cast<std::uint64_t>(seed), "check", "");
        for (auto& part : a.parts) part.mesh_file = catalog.mesh_file(*catalog.find(part.type));
        a.mesh_scale_to_mm = catalog.mesh_scale_to_mm;  // the catalog's own meshes, in its units; the poses are in mm
        ++c.composed;
        if (geometry::contact_components(geometry::derive_assembly_geometry(a, meshes)) == 1) ++c.connected;
      } catch (const common::InputError& e) {
        if (c.first_error.empty()) c.first_error = e.what();
      }
    }
    if (c.composed == 0) {
      check.problems.push_back(fmt::format("no design of {} parts composes ({})", n, c.first_error));
    } else if (c.connected == 0) {
      check.problems.push_back(fmt::format("no design of {} parts holds together: the meshes do not touch where their boxes meet", n));
    }
    check.compositions.push_back(c);
  }
  return check;
}

}  // namespace feasiflow::samples
