#include "geometry/assembly_geometry.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <stdexcept>

#include "common/input_error.h"
#include "common/limits.h"
#include "common/stage_log.h"
#include "geometry/load_mesh.h"

namespace feasiflow::geometry {

using common::InputError;

const SegmentedMesh& SegmentedMeshCache::get(const std::filesystem::path& file, double scale_to_mm) {
  const auto key = std::make_pair(file, scale_to_mm);
  auto it = meshes_.find(key);
  if (it != meshes_.end()) return it->second;
  common::StageLog stage("mesh " + file.filename().string() + ": read and segmented");
  SegmentedMesh loaded;
  loaded.mesh = load_mesh(file, scale_to_mm);
  SegmentedSurfaces regions = segment_surfaces(loaded.mesh, options_.segmentation);
  common::check_limit("part_surfaces", static_cast<std::int64_t>(regions.exterior.size() + regions.interior.size()), file.string(), "",
                      "the mesh's surface count");
  loaded.surfaces = std::move(regions.exterior);
  loaded.interior_surfaces = std::move(regions.interior);
  loaded.volume_mm3 = std::abs(enclosed_volume(loaded.mesh));
  loaded.area_mm2 = surface_area(loaded.mesh);
  Eigen::Vector3d extents = loaded.mesh.vertices_mm.colwise().maxCoeff() -
                            loaded.mesh.vertices_mm.colwise().minCoeff();
  std::sort(extents.data(), extents.data() + 3, std::greater<double>());
  loaded.extents_mm = extents;
  loaded.boundary_edges = boundary_edge_count(loaded.mesh);
  const auto curved = [](const std::vector<Surface>& list) {
    return std::count_if(list.begin(), list.end(), [](const Surface& s) { return s.curved; });
  };
  stage.set_result(std::to_string(loaded.mesh.faces.rows()) + " triangles, " + std::to_string(loaded.surfaces.size()) + " exterior (" +
                   std::to_string(curved(loaded.surfaces)) + " curved) and " + std::to_string(loaded.interior_surfaces.size()) +
                   " interior surfaces");
  return meshes_.emplace(key, std::move(loaded)).first->second;
}

AssemblyGeometry derive_assembly_geometry(const Assembly& assembly, const GeometryOptions& options) {
  SegmentedMeshCache cache(options);
  return derive_assembly_geometry(assembly, cache);
}

namespace {

// Everything of derive_assembly_geometry but the surface distances.
AssemblyGeometry derive_without_distances(const Assembly& assembly, SegmentedMeshCache& meshes) {
  const GeometryOptions& options = meshes.options();
  AssemblyGeometry geometry;
  geometry.name = assembly.name;
  std::vector<const SegmentedMesh*> segmented;
  for (const AssemblyPart& part : assembly.parts) {
    try {
      segmented.push_back(&meshes.get(part.mesh_file, assembly.mesh_scale_to_mm));
    } catch (const InputError& e) {
      throw InputError(e.file(), "mesh of part '" + part.id + "'" + (e.field().empty() ? "" : ", " + e.field()),
                       e.message());
    }
  }
  std::int64_t surfaces = 0;
  for (const SegmentedMesh* mesh : segmented) surfaces += static_cast<std::int64_t>(mesh->surfaces.size() + mesh->interior_surfaces.size());
  common::check_limit("design_surfaces", surfaces, assembly.name, "parts", "the design's surface count");
  if (assembly.table_z_mm) {
    geometry.table_z_mm = *assembly.table_z_mm;
  } else {
    geometry.table_z_mm = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < segmented.size(); ++i) {
      const Eigen::Isometry3d& pose = assembly.parts[i].pose;
      const double lowest = (segmented[i]->mesh.vertices_mm * pose.linear().row(2).transpose()).minCoeff() + pose.translation().z();
      geometry.table_z_mm = std::min(geometry.table_z_mm, lowest);
    }
  }
  const Eigen::Translation3d onto_table(0.0, 0.0, -geometry.table_z_mm);
  for (std::size_t i = 0; i < segmented.size(); ++i) {
    const AssemblyPart& part = assembly.parts[i];
    const SegmentedMesh& loaded = *segmented[i];
    PartGeometry p;
    p.id = part.id;
    p.type = part.type;
    p.fixture = part.fixture;
    p.pose = onto_table * part.pose;
    p.world_mesh = transformed(loaded.mesh, p.pose);
    p.mesh_key = part.mesh_file.string() + "@" + std::to_string(assembly.mesh_scale_to_mm);
    p.volume_mm3 = loaded.volume_mm3;
    p.area_mm2 = loaded.area_mm2;
    p.extents_mm = loaded.extents_mm;
    if (loaded.boundary_edges > 0) {
      geometry.warnings.push_back("part '" + part.id + "': mesh " + part.mesh_file.string() + " is open or non-manifold (" +
                                  std::to_string(loaded.boundary_edges) +
                                  " boundary edges): its volume, inside and outside are guesses, so contacts and collisions may be wrong");
    }
    for (const Surface& s : loaded.surfaces) {
      p.surfaces.push_back(static_cast<int>(geometry.surfaces.size()));
      geometry.surfaces.push_back(transformed(s, p.pose));
      geometry.surface_part.push_back(static_cast<int>(geometry.parts.size()));
    }
    geometry.parts.push_back(std::move(p));
  }
  // Contacts among the exterior surfaces and the interior ones, which are placed after them: when
  // no interior surface touches anything the contacts stand as they are; else the touched interior
  // surfaces join their parts' surfaces and the contacts are found again on that list.
  std::vector<Surface> candidates = geometry.surfaces;
  std::vector<int> candidate_part = geometry.surface_part;
  // Each surface's memo key: its mesh, its number there (interior ones after the exterior), the pose.
  const auto key_of = [&](std::size_t part, std::size_t surface) {
    SurfaceKey key;
    key.source = segmented[part];
    key.index = static_cast<int>(surface);
    const Eigen::Matrix<double, 3, 4> pose = geometry.parts[part].pose.affine();
    std::copy(pose.data(), pose.data() + 12, key.pose.begin());
    return key;
  };
  std::vector<SurfaceKey> candidate_key;
  for (std::size_t i = 0; i < segmented.size(); ++i) {
    for (std::size_t s = 0; s < segmented[i]->surfaces.size(); ++s) candidate_key.push_back(key_of(i, s));
  }
  for (std::size_t i = 0; i < segmented.size(); ++i) {
    const auto& interior = segmented[i]->interior_surfaces;
    for (std::size_t s = 0; s < interior.size(); ++s) {
      candidates.push_back(transformed(interior[s], geometry.parts[i].pose));
      candidate_part.push_back(static_cast<int>(i));
      candidate_key.push_back(key_of(i, segmented[i]->surfaces.size() + s));
    }
  }
  {
    common::StageLog contact_stage(assembly.name + ": contacts", common::StageLog::kPerDesignMinimumMs);
    geometry.contacts = find_surface_contacts(candidates, candidate_part, options.contact, candidate_key, meshes.contact_memo());
    const int exterior_count = static_cast<int>(geometry.surfaces.size());
    std::vector<bool> touched(candidates.size(), false);
    bool any_interior = false;
    for (const SurfaceContact& c : geometry.contacts) {
      for (const int s : {c.surface_a, c.surface_b}) {
        touched[static_cast<std::size_t>(s)] = true;
        any_interior = any_interior || s >= exterior_count;
      }
    }
    if (any_interior) {
      geometry.surfaces.clear();
      geometry.surface_part.clear();
      std::vector<SurfaceKey> surface_key;
      for (std::size_t i = 0; i < geometry.parts.size(); ++i) {
        PartGeometry& p = geometry.parts[i];
        std::vector<int> own = p.surfaces;
        for (std::size_t s = static_cast<std::size_t>(exterior_count); s < candidates.size(); ++s) {
          if (touched[s] && candidate_part[s] == static_cast<int>(i)) own.push_back(static_cast<int>(s));
        }
        p.surfaces.clear();
        for (const int s : own) {
          p.surfaces.push_back(static_cast<int>(geometry.surfaces.size()));
          geometry.surfaces.push_back(candidates[static_cast<std::size_t>(s)]);
          geometry.surface_part.push_back(static_cast<int>(i));
          surface_key.push_back(candidate_key[static_cast<std::size_t>(s)]);
        }
      }
      geometry.contacts = find_surface_contacts(geometry.surfaces, geometry.surface_part, options.contact, surface_key, meshes.contact_memo());
    }
    contact_stage.set_result(std::to_string(geometry.contacts.size()) + " among " + std::to_string(geometry.surfaces.size()) + " surfaces");
  }
  return geometry;
}

// The parts' surfaces of a and b are the same (count, part and place of each).
bool same_surfaces(const AssemblyGeometry& a, const AssemblyGeometry& b) {
  if (a.surfaces.size() != b.surfaces.size() || a.surface_part != b.surface_part) return false;
  for (std::size_t i = 0; i < a.surfaces.size(); ++i) {
    if (a.surfaces[i].area_mm2 != b.surfaces[i].area_mm2 || a.surfaces[i].centroid_mm != b.surfaces[i].centroid_mm) return false;
  }
  return true;
}

}  // namespace

AssemblyGeometry derive_assembly_geometry(const Assembly& assembly, SegmentedMeshCache& meshes) {
  AssemblyGeometry geometry = derive_without_distances(assembly, meshes);
  if (meshes.options().with_distances) {
    common::StageLog stage(assembly.name + ": surface distances", common::StageLog::kPerDesignMinimumMs);
    geometry.distances = surface_distances(geometry.surfaces, geometry.surface_part, meshes.options().distance);
    stage.set_result(std::to_string(geometry.distances.size()) + " surface pairs");
  }
  return geometry;
}

AssemblyGeometry derive_moved_geometry(const Assembly& moved_assembly, int moved_part, const AssemblyGeometry& before,
                                       SegmentedMeshCache& meshes) {
  AssemblyGeometry geometry = derive_without_distances(moved_assembly, meshes);
  if (!meshes.options().with_distances) return geometry;
  if (moved_part < 0 || moved_part >= static_cast<int>(geometry.parts.size()) || geometry.parts.size() != before.parts.size()) {
    throw std::invalid_argument("derive_moved_geometry: no part " + std::to_string(moved_part) + " in both designs");
  }
  // The other parts' surfaces as they were (the move touches no other interior wall): their pairs'
  // distances stand; otherwise the surface indices differ and every pair is measured again.
  AssemblyGeometry others_as_before = geometry;
  for (std::size_t i = 0; i < geometry.surfaces.size(); ++i) {
    if (geometry.surface_part[i] == moved_part && i < before.surfaces.size()) others_as_before.surfaces[i] = before.surfaces[i];
  }
  if (!same_surfaces(others_as_before, before)) {
    geometry.distances = surface_distances(geometry.surfaces, geometry.surface_part, meshes.options().distance);
    return geometry;
  }
  geometry.distances = surface_distances(geometry.surfaces, geometry.surface_part, meshes.options().distance, moved_part);
  for (const SurfaceDistance& d : before.distances) {
    if (before.surface_part[static_cast<std::size_t>(d.surface_a)] != moved_part && before.surface_part[static_cast<std::size_t>(d.surface_b)] != moved_part) {
      geometry.distances.push_back(d);
    }
  }
  std::sort(geometry.distances.begin(), geometry.distances.end(), [](const SurfaceDistance& a, const SurfaceDistance& b) {
    return std::make_pair(a.surface_a, a.surface_b) < std::make_pair(b.surface_a, b.surface_b);
  });
  return geometry;
}

GeometryOptions contacts_only() {
  GeometryOptions o;
  o.with_distances = false;
  return o;
}

}  // namespace feasiflow::geometry
