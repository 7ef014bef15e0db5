// derive_assembly_geometry: from an Assembly (meshes + poses) to its parts, planar surfaces,
// contacts and surface distances, all in world coordinates (mm). The entry point of geometry/.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "geometry/assembly.h"
#include "geometry/surface.h"
#include "geometry/segment_surfaces.h"
#include "geometry/surface_contacts.h"
#include "geometry/surface_distances.h"
#include "geometry/triangle_mesh.h"

namespace feasiflow::geometry {

struct PartGeometry {
  std::string id;
  std::string type;                 // catalog type, empty when unknown
  bool fixture = false;             // placed first by the cell, never grasped (assembly.json)
  Eigen::Isometry3d pose;           // part frame → world
  TriangleMesh world_mesh;          // mesh in world coordinates (mm)
  std::string mesh_key;             // identifies the mesh file (and unit scale): parts sharing it share geometry
  double volume_mm3 = 0.0;
  double area_mm2 = 0.0;
  Eigen::Vector3d extents_mm;       // part-frame bounding-box side lengths, largest first
  std::vector<int> surfaces;        // indices into AssemblyGeometry::surfaces
};

// World coordinates here are the design's, moved along z so that the table is z = 0: the planner,
// the renders and the statistics all stand on that plane.
struct AssemblyGeometry {
  std::string name;
  double table_z_mm = 0.0;               // the table's height in the design's own frame
  std::vector<PartGeometry> parts;
  std::vector<Surface> surfaces;   // world frame, grouped by part in part order
  std::vector<int> surface_part;         // surface i belongs to parts[surface_part[i]]
  std::vector<SurfaceContact> contacts;
  std::vector<SurfaceDistance> distances;
  // What the geometry may get wrong, one line each naming the part (an open or non-manifold mesh).
  std::vector<std::string> warnings;
};

struct GeometryOptions {
  SurfaceSegmentationOptions segmentation;
  ContactOptions contact;
  DistanceOptions distance;
  bool with_distances = true;  // the planner needs contacts only
};

// Options for what the planner needs: contacts, no distances.
GeometryOptions contacts_only();

// A mesh loaded and segmented in its own frame, shared by every part that uses the file.
struct SegmentedMesh {
  TriangleMesh mesh;                    // part frame (mm)
  std::vector<Surface> surfaces;  // part frame
  std::vector<Surface> interior_surfaces;  // part frame: walls of cavities (segment_surfaces)
  double volume_mm3 = 0.0;
  double area_mm2 = 0.0;
  Eigen::Vector3d extents_mm;           // bounding-box side lengths, largest first
  int boundary_edges = 0;               // 0 when closed
};

// Segmented meshes by (file, unit scale), the contacts found between their surfaces, and the
// geometry options every derivation through the cache uses: batch work over many assemblies that share catalog meshes keeps one cache, so that
// each file is read and segmented once and every design gets the same geometry. Not thread-safe.
class SegmentedMeshCache {
 public:
  explicit SegmentedMeshCache(GeometryOptions options = {}) : options_(std::move(options)) {}
  const GeometryOptions& options() const { return options_; }
  const SegmentedMesh& get(const std::filesystem::path& file, double scale_to_mm);
  // Contacts between the cached meshes' surfaces at poses seen before (derivations of designs
  // that share parts at the same poses measure only the pairs that changed).
  SurfaceContactMemo& contact_memo() { return contact_memo_; }

 private:
  GeometryOptions options_;
  std::map<std::pair<std::filesystem::path, double>, SegmentedMesh> meshes_;
  SurfaceContactMemo contact_memo_;
};

// Loads every mesh (once per distinct file, through the cache, with its options), segments it in its part
// frame, places the surfaces with the part's pose moved so that the table (the assembly's table_z,
// else the design's lowest point) is z = 0, and derives contacts and distances. An interior surface
// of a part (the wall of a groove, notch, mortise or slot) is one of its surfaces when another part
// touches it (a tenon in its mortise). Throws
// InputError for a missing or corrupt mesh, naming the mesh file and the part.
AssemblyGeometry derive_assembly_geometry(const Assembly& assembly, SegmentedMeshCache& cache);
// The same with a cache of its own.
AssemblyGeometry derive_assembly_geometry(const Assembly& assembly, const GeometryOptions& options = {});

// The geometry of a design after one of its parts moved, from `before`, the geometry of the design
// before the move (both through this cache): contacts are found again in full (a curved facet
// touches its nearest surface, whichever part moved), surface distances only for the pairs with
// moved_part, the others taken from `before` — unless the move changed the other parts' surfaces
// (an interior wall now touched or free), when all are measured again. Equal to
// derive_assembly_geometry(moved_assembly, cache); for probes that move one part a little
// (gradient maps, counterfactual searches), where distances cost the most.
AssemblyGeometry derive_moved_geometry(const Assembly& moved_assembly, int moved_part, const AssemblyGeometry& before,
                                       SegmentedMeshCache& cache);

}  // namespace feasiflow::geometry
