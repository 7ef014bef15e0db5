// Simple statistics of a design that need no learning: counts, contact areas, sizes, layers, and
// the planner's pairwise blocking counts. A benchmark whose labels one of them predicts says little
// about a learned model: the generator matches its pairs on them, and the difficulty report and
// Table 1's baseline rows (analysis/baselines/) measure how well they predict the labels.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "common/part_types.h"
#include "geometry/assembly_geometry.h"
#include "graph/planner/assembly_planner.h"

namespace feasiflow::samples {

// The statistics' names, in column order: parts, count_<type> for each catalog type, contacts,
// contact_area_mm2 (total), largest_contact_mm2, surfaces, extent_long_mm and extent_short_mm (of
// the footprint), height_mm, footprint_area_mm2, layers (parts not resting on the table), and the
// planner's BlockingCounts (blocked_approaches, blocked_grasps, parts_that_cannot_go_last, as
// fractions of approaches, grasps and parts).
std::vector<std::string> design_statistic_names(const common::PartCatalog& catalog);

// Which statistics are counts (compared exactly when the generator matches a pair) rather than
// measures in mm or mm² (compared by relative difference); one flag per name.
std::vector<bool> design_statistic_is_count(const common::PartCatalog& catalog);

// One design's statistics ([design_statistic_names(catalog).size()]); geometry needs contacts, not
// distances; blocking: the planner's counts for it (AssemblyPlanner::blocking_counts, or
// PlanResult::blocking).
Eigen::RowVectorXd design_statistics(const geometry::AssemblyGeometry& geometry, const graph::BlockingCounts& blocking,
                                     double touch_tolerance_mm, const common::PartCatalog& catalog);

// The statistics of many designs ([n, names]), meshes read once; progress(done, total) after each.
Eigen::MatrixXd design_statistics(const std::vector<const geometry::Assembly*>& designs, const graph::RobotConfig& robot,
                                  const common::PartCatalog& catalog,
                                  const std::function<void(std::size_t, std::size_t)>& progress = {});


}  // namespace feasiflow::samples
