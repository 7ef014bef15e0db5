// The geometry options every command that derives geometry from meshes takes, in one place.
#pragma once

#include <CLI/CLI.hpp>

#include "geometry/assembly_geometry.h"

namespace feasiflow::apps {

// Registers what counts as a contact on sub: --max-gap-mm, --max-angle-deg (planar faces) and
// --max-curved-angle-deg (curved patches), each writing into contact.
void add_contact_options(CLI::App* sub, geometry::ContactOptions& contact);

// The contact options and, when with_distances (the commands that build the graph), the
// surface-distance options --radius-mm and --spacing-mm.
void add_geometry_options(CLI::App* sub, geometry::GeometryOptions& options, bool with_distances);

// The geometry a model's designs are derived with: the model's own (model.json "geometry"), with
// given's with_distances. An option on sub's command line whose value differs from the model's is
// refused (InputError naming it): a score of geometry made otherwise means nothing.
geometry::GeometryOptions model_geometry(const CLI::App* sub, const geometry::GeometryOptions& given, const geometry::GeometryOptions& model);

// Prints the geometry's warnings (open meshes…) on the log, one line each.
void log_geometry_warnings(const geometry::AssemblyGeometry& geometry);

}  // namespace feasiflow::apps
