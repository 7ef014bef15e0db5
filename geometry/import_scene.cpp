#include "geometry/import_scene.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>

#include "common/atomic_file.h"
#include "common/input_error.h"
#include "geometry/internal/assimp_scene.h"
#include "geometry/internal/file_bytes.h"
#include "geometry/load_mesh.h"
#include "geometry/write_obj.h"

namespace feasiflow::geometry {

using common::InputError;
using internal::lower_case_extension;

namespace {

// The rotation that takes the file's up axis to +z.
Eigen::Matrix3d up_to_z(UpAxis up) {
  switch (up) {
    case UpAxis::x: return Eigen::AngleAxisd(-M_PI / 2.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
    case UpAxis::y: return Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
    case UpAxis::z: break;
  }
  return Eigen::Matrix3d::Identity();
}

// The rotation nearest to linear (polar decomposition), a proper one (det +1).
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& linear) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(linear, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  if ((u * svd.matrixV().transpose()).determinant() < 0.0) u.col(2) *= -1.0;
  return u * svd.matrixV().transpose();
}

// A part id from a node or file name: letters, digits, '-' and '_' kept, anything else '_'.
// Unique regardless of case (taken holds lower-case ids), since each id names a mesh file and some
// file systems ignore case.
std::string part_id_from(const std::string& raw, std::set<std::string>& taken) {
  std::string id;
  for (const char c : raw) id += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  if (id.empty() || std::all_of(id.begin(), id.end(), [](char c) { return c == '_'; })) id = "part";
  const auto lower = [](std::string t) {
    for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return t;
  };
  std::string unique = id;
  for (int k = 2; taken.count(lower(unique)) > 0; ++k) unique = id + "_" + std::to_string(k);
  taken.insert(lower(unique));
  return unique;
}

struct NodePart {
  std::string name;
  Eigen::Matrix4d world;           // node → file's world (file units)
  std::vector<unsigned> meshes;    // the node's meshes
};

void collect_nodes(const aiNode* node, const Eigen::Matrix4d& parent, std::vector<NodePart>& out) {
  Eigen::Matrix4d local;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) local(r, c) = node->mTransformation[static_cast<unsigned>(r)][static_cast<unsigned>(c)];
  }
  const Eigen::Matrix4d world = parent * local;
  if (node->mNumMeshes > 0) out.push_back({node->mName.C_Str(), world, std::vector<unsigned>(node->mMeshes, node->mMeshes + node->mNumMeshes)});
  for (unsigned i = 0; i < node->mNumChildren; ++i) collect_nodes(node->mChildren[i], world, out);
}

const std::set<std::string>& mesh_extensions() {
  static const std::set<std::string> extensions{".obj", ".stl", ".ply", ".off", ".gltf", ".glb", ".3mf", ".dae", ".fbx"};
  return extensions;
}

ImportedScene import_file(const std::filesystem::path& file, const SceneImportOptions& options) {
  Assimp::Importer importer;
  const aiScene* scene = read_assimp_scene(importer, file, false);
  std::vector<NodePart> nodes;
  collect_nodes(scene->mRootNode, Eigen::Matrix4d::Identity(), nodes);
  if (nodes.empty()) throw InputError(file.string(), "", "no scene node holds a mesh");
  ImportedScene out;
  std::set<std::string> ids;
  // Nodes whose transform is rigid share one mesh file per set of meshes.
  std::map<std::vector<unsigned>, int> rigid_mesh;
  for (const NodePart& node : nodes) {
    const std::string field = "node '" + node.name + "'";
    if (!node.world.allFinite()) throw InputError(file.string(), field, "transform is NaN or Inf");
    const Eigen::Matrix3d linear = node.world.topLeftCorner<3, 3>();
    const Eigen::Matrix3d rotation = nearest_rotation(linear);
    const Eigen::Matrix3d in_part = rotation.transpose() * linear;  // scale, shear, mirror: into the mesh
    // Rigid within single precision (files store float matrices): the mesh is shared as it is.
    const bool rigid = (in_part - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-5;
    AssemblyPart part;
    // Root nodes and nameless ones carry the file's name (assimp calls an STL's root "<STL_BINARY>").
    const bool nameless = node.name.empty() || node.name.front() == '<' || node.name == scene->mRootNode->mName.C_Str();
    part.id = part_id_from(nameless ? file.stem().string() : node.name, ids);
    part.pose.linear() = rotation;
    part.pose.translation() = options.scale_to_mm * node.world.topRightCorner<3, 1>();
    int mesh_index = -1;
    if (rigid) {
      const auto it = rigid_mesh.find(node.meshes);
      if (it != rigid_mesh.end()) mesh_index = it->second;
    }
    if (mesh_index < 0) {
      std::vector<std::array<double, 3>> points;
      std::vector<std::array<std::size_t, 3>> triangles;
      for (const unsigned m : node.meshes) append_assimp_mesh(*scene->mMeshes[m], options.scale_to_mm * in_part, file, field, points, triangles);
      mesh_index = static_cast<int>(out.meshes.size());
      out.meshes.push_back(mesh_from_soup(std::move(points), std::move(triangles), file, field));
      if (rigid) rigid_mesh[node.meshes] = mesh_index;
    }
    out.mesh_of_part.push_back(mesh_index);
    out.assembly.parts.push_back(std::move(part));
  }
  return out;
}

ImportedScene import_folder(const std::filesystem::path& folder, const SceneImportOptions& options) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.is_regular_file() && mesh_extensions().count(lower_case_extension(entry.path())) > 0) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(folder.string(), "", "no mesh files (.obj, .stl, .ply, .off, .gltf, .glb, .3mf, .dae, .fbx)");
  ImportedScene out;
  std::set<std::string> ids;
  for (const auto& file : files) {
    AssemblyPart part;
    part.id = part_id_from(file.stem().string(), ids);
    part.pose = Eigen::Isometry3d::Identity();
    out.mesh_of_part.push_back(static_cast<int>(out.meshes.size()));
    out.meshes.push_back(load_mesh(file, options.scale_to_mm));
    out.assembly.parts.push_back(std::move(part));
  }
  return out;
}

}  // namespace

bool holds_only_gltf(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec)) {
    const std::string e = lower_case_extension(path);
    return e == ".gltf" || e == ".glb";
  }
  bool any = false;
  for (const auto& entry : std::filesystem::directory_iterator(path, ec)) {
    const std::string e = lower_case_extension(entry.path());
    if (!entry.is_regular_file() || mesh_extensions().count(e) == 0) continue;
    if (e != ".gltf" && e != ".glb") return false;
    any = true;
  }
  return any;
}

ImportedScene import_scene(const std::filesystem::path& path, const std::string& name, const SceneImportOptions& options) {
  if (!(options.scale_to_mm > 0.0) || !std::isfinite(options.scale_to_mm)) {
    throw InputError(path.string(), "units", "the unit scale must be a positive finite number");
  }
  std::error_code ec;
  ImportedScene scene = std::filesystem::is_directory(path, ec) ? import_folder(path, options) : import_file(path, options);
  scene.assembly.name = name;
  const Eigen::Isometry3d up(up_to_z(options.up));
  for (std::size_t i = 0; i < scene.assembly.parts.size(); ++i) {
    AssemblyPart& part = scene.assembly.parts[i];
    part.pose = up * part.pose;
    part.mesh_ref = "meshes/" + scene.assembly.parts[static_cast<std::size_t>(
                                    std::find(scene.mesh_of_part.begin(), scene.mesh_of_part.end(), scene.mesh_of_part[i]) -
                                    scene.mesh_of_part.begin())].id + ".obj";
  }
  return scene;
}

void write_imported_scene(const ImportedScene& scene, const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder / "meshes");
  std::set<int> written;
  for (std::size_t i = 0; i < scene.assembly.parts.size(); ++i) {
    const int m = scene.mesh_of_part[i];
    if (!written.insert(m).second) continue;
    const AssemblyPart& part = scene.assembly.parts[i];
    std::filesystem::create_directories((folder / part.mesh_ref).parent_path());
    write_obj(scene.meshes[static_cast<std::size_t>(m)], folder / part.mesh_ref,
              (part.type.empty() ? "part " + part.id : "catalog type " + part.type) + " of " + scene.assembly.name +
                  " (mm, part frame), imported by feasiflow import-scene");
  }
  Assembly assembly = scene.assembly;
  for (AssemblyPart& part : assembly.parts) part.mesh_file = folder / part.mesh_ref;
  common::write_file_atomically(folder / "assembly.json", assembly_to_json(assembly).dump(2) + "\n");
}

}  // namespace feasiflow::geometry
