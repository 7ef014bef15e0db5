#include "samples/catalog/part_catalog.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <cmath>
#include <list>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/part_types.h"
#include "geometry/assembly.h"
#include "geometry/write_obj.h"

namespace feasiflow::samples {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<
    Kernel, CGAL::Triangulation_face_base_with_info_2<int, Kernel>>;
using Tds = CGAL::Triangulation_data_structure_2<CGAL::Triangulation_vertex_base_2<Kernel>, FaceBase>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;

using Polygon2 = std::vector<Eigen::Vector2d>;

// Triangles of the region inside outer and outside every hole, as indices into the concatenation
// outer, holes[0], holes[1], …; counter-clockwise. Constrained Delaunay triangulation of all
// boundary edges, then faces at odd nesting depth (flood fill across constraints) are inside.
std::vector<Eigen::Vector3i> triangulate_polygon(const Polygon2& outer, const std::vector<Polygon2>& holes) {
  Cdt cdt;
  std::map<Cdt::Vertex_handle, int> index_of;
  int next = 0;
  auto insert_ring = [&](const Polygon2& ring) {
    std::vector<Cdt::Vertex_handle> handles;
    for (const Eigen::Vector2d& p : ring) {
      Cdt::Vertex_handle h = cdt.insert(Cdt::Point(p.x(), p.y()));
      index_of[h] = next++;
      handles.push_back(h);
    }
    for (std::size_t i = 0; i < handles.size(); ++i) {
      cdt.insert_constraint(handles[i], handles[(i + 1) % handles.size()]);
    }
  };
  insert_ring(outer);
  for (const Polygon2& hole : holes) insert_ring(hole);

  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = -1;
  std::list<Cdt::Edge> border;
  auto flood = [&](Cdt::Face_handle start, int depth) {
    std::list<Cdt::Face_handle> queue{start};
    while (!queue.empty()) {
      Cdt::Face_handle f = queue.front();
      queue.pop_front();
      if (f->info() != -1) continue;
      f->info() = depth;
      for (int i = 0; i < 3; ++i) {
        Cdt::Face_handle n = f->neighbor(i);
        if (n->info() != -1) continue;
        if (cdt.is_constrained(Cdt::Edge(f, i))) border.push_back(Cdt::Edge(f, i));
        else queue.push_back(n);
      }
    }
  };
  flood(cdt.infinite_face(), 0);
  while (!border.empty()) {
    const Cdt::Edge e = border.front();
    border.pop_front();
    Cdt::Face_handle n = e.first->neighbor(e.second);
    if (n->info() == -1) flood(n, e.first->info() + 1);
  }

  std::vector<Eigen::Vector3i> triangles;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info() % 2 != 1) continue;
    triangles.emplace_back(index_of.at(f->vertex(0)), index_of.at(f->vertex(1)),
                           index_of.at(f->vertex(2)));
  }
  return triangles;
}

// Extrudes the region (outer counter-clockwise, holes clockwise, in the (s, t) plane) along w from
// w0 to w1; axes maps (s, t, w) to (x, y, z) columns and must be a proper rotation.
geometry::TriangleMesh extrude(const Polygon2& outer, const std::vector<Polygon2>& holes, double w0,
                               double w1, const Eigen::Matrix3d& axes) {
  std::vector<Polygon2> rings{outer};
  rings.insert(rings.end(), holes.begin(), holes.end());
  std::vector<Eigen::Vector2d> ring_points;
  for (const Polygon2& ring : rings) ring_points.insert(ring_points.end(), ring.begin(), ring.end());
  const int n = static_cast<int>(ring_points.size());

  geometry::TriangleMesh mesh;
  mesh.vertices_mm.resize(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    mesh.vertices_mm.row(i) = (axes * Eigen::Vector3d(ring_points[i].x(), ring_points[i].y(), w0)).transpose();
    mesh.vertices_mm.row(n + i) = (axes * Eigen::Vector3d(ring_points[i].x(), ring_points[i].y(), w1)).transpose();
  }
  std::vector<Eigen::Vector3i> faces;
  for (const Eigen::Vector3i& t : triangulate_polygon(outer, holes)) {
    faces.emplace_back(t[0], t[2], t[1]);                 // w0 cap faces -w
    faces.emplace_back(n + t[0], n + t[1], n + t[2]);     // w1 cap faces +w
  }
  int base = 0;
  for (const Polygon2& ring : rings) {
    const int m = static_cast<int>(ring.size());
    for (int i = 0; i < m; ++i) {
      const int a = base + i, b = base + (i + 1) % m;
      faces.emplace_back(a, b, n + b);
      faces.emplace_back(a, n + b, n + a);
    }
    base += m;
  }
  mesh.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) mesh.faces.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  return mesh;
}

// One side of the profile outline, for the bottom side (t = -20) walking in +s, relative to the
// cross-section centre: the 8 mm T-slot cut into the face.
Polygon2 slot_path() {
  const double face = 20.0, half_opening = 4.0, lip = 4.5, half_undercut = 8.0, undercut = 5.0;
  return {{-half_opening, -face},
          {-half_opening, -face + lip},
          {-half_undercut, -face + lip},
          {-half_undercut, -face + lip + undercut},
          {half_undercut, -face + lip + undercut},
          {half_undercut, -face + lip},
          {half_opening, -face + lip},
          {half_opening, -face}};
}

}  // namespace

geometry::TriangleMesh make_profile_mesh(double length_mm) {
  const double half = 20.0, bore_radius = 3.4;
  const int bore_sides = 16;
  const Eigen::Vector2d centre(0.0, 20.0);  // (y, z) of the cross-section centre
  Polygon2 outer;
  for (int side = 0; side < 4; ++side) {
    const double angle = side * M_PI / 2.0;
    const Eigen::Matrix2d rotation = Eigen::Rotation2Dd(angle).toRotationMatrix();
    outer.push_back(centre + rotation * Eigen::Vector2d(-half, -half));
    for (const Eigen::Vector2d& p : slot_path()) outer.push_back(centre + rotation * p);
  }
  Polygon2 bore;
  for (int k = 0; k < bore_sides; ++k) {  // clockwise
    const double angle = -2.0 * M_PI * k / bore_sides;
    bore.push_back(centre + bore_radius * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
  }
  Eigen::Matrix3d axes;  // (s, t, w) = (y, z, x)
  axes << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  return extrude(outer, {bore}, -length_mm / 2.0, length_mm / 2.0, axes);
}

geometry::TriangleMesh make_angle_bracket_mesh() {
  const double leg = 40.0, wall = 4.0, height = 40.0;
  const Polygon2 outline{{0, 0}, {leg, 0}, {leg, wall}, {wall, wall}, {wall, leg}, {0, leg}};
  return extrude(outline, {}, 0.0, height, Eigen::Matrix3d::Identity());
}

std::string catalog_mesh_file_name(const std::string& type) { return type + ".obj"; }

std::vector<CatalogPart> part_catalog() {
  using namespace common::part_type;
  std::vector<CatalogPart> parts;
  for (const common::PartType& t : common::builtin_part_catalog().types) {
    geometry::TriangleMesh mesh;
    if (t.name == profile_200) {
      mesh = make_profile_mesh(200.0);
    } else if (t.name == profile_300) {
      mesh = make_profile_mesh(300.0);
    } else if (t.name == angle_bracket) {
      mesh = make_angle_bracket_mesh();
    } else {
      throw std::logic_error("part catalog: no mesh for part type " + t.name);  // a type added to the built-in catalog without one
    }
    parts.push_back({t.name, catalog_mesh_file_name(t.name), mesh});
  }
  return parts;
}

namespace {

constexpr double kBoardMm = 18.0;  // chipboard thickness

std::vector<CatalogPart> flat_pack_parts() {
  const auto panel = [](double length) {
    return geometry::box_mesh(Eigen::Vector3d(-length / 2, -kBoardMm / 2, 0), Eigen::Vector3d(length / 2, kBoardMm / 2, 200));
  };
  return {{"side_panel_400", catalog_mesh_file_name("side_panel_400"), panel(400)},
          {"side_panel_600", catalog_mesh_file_name("side_panel_600"), panel(600)},
          {"shelf_board_400", catalog_mesh_file_name("shelf_board_400"),
           geometry::box_mesh(Eigen::Vector3d(-200, -75, 0), Eigen::Vector3d(200, 75, kBoardMm))},
          {"corner_block", catalog_mesh_file_name("corner_block"), geometry::box_mesh(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(30))}};
}

std::vector<std::filesystem::path> write_catalog(const common::PartCatalog& catalog, const std::vector<CatalogPart>& parts,
                                                 const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  std::vector<std::filesystem::path> written;
  for (const CatalogPart& part : parts) {
    const std::filesystem::path file = folder / part.file_name;
    geometry::write_obj(part.mesh, file, "feasiflow catalog part " + part.type + " (mm), see samples/catalog/part_catalog.h");
    written.push_back(file);
  }
  common::write_file_atomically(folder / "catalog.json", common::part_catalog_to_json(catalog).dump(2) + "\n");
  written.push_back(folder / "catalog.json");
  return written;
}

}  // namespace

std::vector<std::filesystem::path> write_part_catalog(const std::filesystem::path& folder) {
  return write_catalog(common::builtin_part_catalog(), part_catalog(), folder);
}

std::vector<std::string> shipped_catalog_names() { return {common::builtin_part_catalog().name, "flat-pack"}; }

common::PartCatalog flat_pack_catalog() {
  common::PartCatalog c;
  c.name = "flat-pack";
  c.grid_mm = 50.0;
  const int colours[] = {0, 2, 3, 1};
  const common::PartRole roles[] = {common::PartRole::member, common::PartRole::member, common::PartRole::member, common::PartRole::connector};
  int i = 0;
  for (const CatalogPart& p : flat_pack_parts()) {
    c.types.push_back({p.type, roles[i], p.file_name, colours[i], "", 0});
    ++i;
  }
  return c;
}

std::vector<std::filesystem::path> write_shipped_catalog(const std::string& name, const std::filesystem::path& folder) {
  if (name == common::builtin_part_catalog().name) return write_part_catalog(folder);
  if (name == "flat-pack") return write_catalog(flat_pack_catalog(), flat_pack_parts(), folder);
  throw std::invalid_argument("no shipped catalog " + name);
}

}  // namespace feasiflow::samples
