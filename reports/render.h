// Off-screen 3D renders of an assembly with OSMesa (software OpenGL: no display, no GPU, the same
// pixels for the same scene): shaded part meshes on a table plane, seen from a fixed
// three-quarter view or from the top; parts coloured by type or by a per-part value, contact
// surfaces highlighted, arrows for part moves.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "common/part_types.h"
#include "geometry/assembly_geometry.h"
#include "reports/image.h"

namespace feasiflow::reports {

struct PartArrow {
  int part = 0;
  Eigen::Vector2d translation_mm = Eigen::Vector2d::Zero();  // drawn from the part's centre
};

struct RenderOptions {
  enum class View { three_quarter, top } view = View::three_quarter;
  int width = 480, height = 360;
  std::vector<Colour> part_colours;  // one per part; empty: by part type (palette)
  common::PartCatalog catalog = common::builtin_part_catalog();  // whose colours the types get
  bool highlight_contacts = true;
  std::vector<PartArrow> arrows;
};

// Throws std::runtime_error when no OSMesa context can be made.
Image render_assembly(const geometry::AssemblyGeometry& geometry, const RenderOptions& options = {});

// Part colours for values (e.g. gradient sensitivities): viridis over [0, max] when all are
// non-negative, the diverging map over [−m, m] otherwise.
std::vector<Colour> colours_for_values(const std::vector<double>& values);

}  // namespace feasiflow::reports
