// Internal to geometry/: the CGAL mesh type and its conversions. Only geometry's .cpp files include
// this header, so that CGAL stays out of the public headers.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include "geometry/triangle_mesh.h"

namespace feasiflow::geometry {

using CgalKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalPoint = CgalKernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<CgalPoint>;

SurfaceMesh to_surface_mesh(const TriangleMesh& mesh);
TriangleMesh to_triangle_mesh(const SurfaceMesh& mesh);

}  // namespace feasiflow::geometry
