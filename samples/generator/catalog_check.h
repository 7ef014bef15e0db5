// check_catalog: what `feasiflow parts check` tells a user about a catalog of their own parts before
// a data set is made of it — each type's size and flat sides as the generator measures them, and
// whether designs compose and hold together.
#pragma once

#include <string>
#include <vector>

#include "common/part_types.h"
#include "samples/generator/catalog_generator.h"

namespace feasiflow::samples {

struct CatalogCheck {
  std::vector<CatalogPartShape> shapes;  // per type, in catalog order
  struct Composition {
    int n_parts = 0, tried = 0, composed = 0, connected = 0;  // designs tried, made, whose parts all touch
    std::string first_error;                                  // why the first one that failed did
  };
  std::vector<Composition> compositions;  // per part count asked for
  std::vector<std::string> problems;      // what is wrong, one sentence each (empty: none)
};

// Inputs: a catalog (read_part_catalog), the part counts to compose, designs to try per count
// (seeds 1…designs). Throws InputError only where the catalog cannot be measured at all (a mesh
// that does not read); everything else lands in problems: a type under 1 mm or over 20 m (meshes
// not in mm), one with no flat side for another to rest on, part counts for which no design
// composes or none holds together.
CatalogCheck check_catalog(const common::PartCatalog& catalog, const std::vector<int>& part_counts, int designs);

}  // namespace feasiflow::samples
