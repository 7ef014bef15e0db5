#include "geometry/assembly_geometry.h"

#include <algorithm>
#include <functional>

#include "common/input_error.h"
#include "geometry/load_mesh.h"

namespace feasiflow::geometry {

using common::InputError;

const SegmentedMesh& SegmentedMeshCache::get(const std::filesystem::path& file, double scale_to_mm,
                                             const SurfaceSegmentationOptions& options) {
  const auto key = std::make_pair(file, scale_to_mm);
  auto it = meshes_.find(key);
  if (it != meshes_.end()) return it->second;
  SegmentedMesh loaded;
  loaded.mesh = load_mesh(file, scale_to_mm);
  loaded.surfaces = segment_planar_surfaces(loaded.mesh, options);
  loaded.volume_mm3 = std::abs(enclosed_volume(loaded.mesh));
  loaded.area_mm2 = surface_area(loaded.mesh);
  Eigen::Vector3d extents = loaded.mesh.vertices_mm.colwise().maxCoeff() -
                            loaded.mesh.vertices_mm.colwise().minCoeff();
  std::sort(extents.data(), extents.data() + 3, std::greater<double>());
  loaded.extents_mm = extents;
  return meshes_.emplace(key, std::move(loaded)).first->second;
}

AssemblyGeometry derive_assembly_geometry(const Assembly& assembly, const GeometryOptions& options,
                                          SegmentedMeshCache* cache) {
  AssemblyGeometry geometry;
  geometry.name = assembly.name;
  SegmentedMeshCache local_cache;
  SegmentedMeshCache& meshes = cache != nullptr ? *cache : local_cache;
  for (const AssemblyPart& part : assembly.parts) {
    const SegmentedMesh* segmented = nullptr;
    try {
      segmented = &meshes.get(part.mesh_file, assembly.mesh_scale_to_mm, options.segmentation);
    } catch (const InputError& e) {
      throw InputError(e.file(), "mesh of part '" + part.id + "'" + (e.field().empty() ? "" : ", " + e.field()),
                       e.message());
    }
    const SegmentedMesh& loaded = *segmented;
    PartGeometry p;
    p.id = part.id;
    p.type = part.type;
    p.pose = part.pose;
    p.world_mesh = transformed(loaded.mesh, part.pose);
    p.mesh_key = part.mesh_file.string() + "@" + std::to_string(assembly.mesh_scale_to_mm);
    p.volume_mm3 = loaded.volume_mm3;
    p.area_mm2 = loaded.area_mm2;
    p.extents_mm = loaded.extents_mm;
    for (const PlanarSurface& s : loaded.surfaces) {
      p.surfaces.push_back(static_cast<int>(geometry.surfaces.size()));
      geometry.surfaces.push_back(transformed(s, part.pose));
      geometry.surface_part.push_back(static_cast<int>(geometry.parts.size()));
    }
    geometry.parts.push_back(std::move(p));
  }
  geometry.contacts = find_surface_contacts(geometry.surfaces, geometry.surface_part, options.contact);
  if (options.with_distances) {
    geometry.distances = surface_distances(geometry.surfaces, geometry.surface_part, options.distance);
  }
  return geometry;
}

GeometryOptions contacts_only() {
  GeometryOptions o;
  o.with_distances = false;
  return o;
}

}  // namespace feasiflow::geometry
