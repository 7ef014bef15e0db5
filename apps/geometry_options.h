// The geometry options every command that derives geometry from meshes takes, in one place.
#pragma once

#include <CLI/CLI.hpp>

#include "geometry/assembly_geometry.h"

namespace feasiflow::apps {

// Registers --max-gap-mm and --max-angle-deg (contacts) on sub and, when with_distances, the
// surface-distance options --radius-mm and --spacing-mm; each writes into options.
void add_geometry_options(CLI::App* sub, geometry::GeometryOptions& options, bool with_distances);

// Prints the geometry's warnings (open meshes…) on the log, one line each.
void log_geometry_warnings(const geometry::AssemblyGeometry& geometry);

}  // namespace feasiflow::apps
