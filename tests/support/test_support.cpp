#include "tests/support/test_support.h"

#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace feasiflow::test {

TemporaryFolder::TemporaryFolder() {
  std::random_device device;
  path_ = std::filesystem::temp_directory_path() /
          ("feasiflow-test-" + std::to_string(::getpid()) + "-" + std::to_string(device()));
  std::filesystem::create_directories(path_);
}

TemporaryFolder::~TemporaryFolder() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void export_mesh(const geometry::TriangleMesh& mesh, const std::filesystem::path& file,
                 const std::string& format_id) {
  aiScene scene;
  scene.mRootNode = new aiNode();
  scene.mMaterials = new aiMaterial*[1]{new aiMaterial()};
  scene.mNumMaterials = 1;
  scene.mMeshes = new aiMesh*[1]{new aiMesh()};
  scene.mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mRootNode->mNumMeshes = 1;
  aiMesh* m = scene.mMeshes[0];
  m->mMaterialIndex = 0;
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = static_cast<unsigned>(mesh.vertices_mm.rows());
  m->mVertices = new aiVector3D[m->mNumVertices];
  for (unsigned v = 0; v < m->mNumVertices; ++v) {
    m->mVertices[v] = aiVector3D(static_cast<float>(mesh.vertices_mm(v, 0)),
                                 static_cast<float>(mesh.vertices_mm(v, 1)),
                                 static_cast<float>(mesh.vertices_mm(v, 2)));
  }
  m->mNumFaces = static_cast<unsigned>(mesh.faces.rows());
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    m->mFaces[f].mNumIndices = 3;
    m->mFaces[f].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) m->mFaces[f].mIndices[k] = static_cast<unsigned>(mesh.faces(f, k));
  }
  std::filesystem::create_directories(file.parent_path());
  Assimp::Exporter exporter;
  if (exporter.Export(&scene, format_id, file.string()) != AI_SUCCESS) {
    throw std::runtime_error("assimp export " + format_id + " failed: " + exporter.GetErrorString());
  }
}

void convert_scene(const std::filesystem::path& from, const std::filesystem::path& to, const std::string& format_id) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(from.string(), 0);
  if (scene == nullptr) throw std::runtime_error("assimp cannot read " + from.string() + ": " + importer.GetErrorString());
  Assimp::Exporter exporter;
  if (exporter.Export(scene, format_id, to.string()) != AI_SUCCESS) {
    throw std::runtime_error("assimp export " + format_id + " failed: " + exporter.GetErrorString());
  }
}

geometry::TriangleMesh mesh_of(const std::vector<Eigen::Vector3d>& vertices, const std::vector<Eigen::Vector3i>& faces) {
  geometry::TriangleMesh mesh;
  mesh.vertices_mm.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  for (std::size_t v = 0; v < vertices.size(); ++v) mesh.vertices_mm.row(static_cast<Eigen::Index>(v)) = vertices[v].transpose();
  mesh.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) mesh.faces.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  return mesh;
}

geometry::TriangleMesh cylinder_mesh(double outer_radius_mm, double height_mm, int n, double inner_radius_mm,
                                     double first_vertex_deg) {
  const bool tube = inner_radius_mm > 0.0;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;
  auto ring = [&](double radius, double z) {
    const int first = static_cast<int>(vertices.size());
    for (int i = 0; i < n; ++i) {
      const double angle = (first_vertex_deg + 360.0 * i / n) * M_PI / 180.0;
      vertices.emplace_back(radius * std::cos(angle), radius * std::sin(angle), z);
    }
    return first;
  };
  const int outer_bottom = ring(outer_radius_mm, 0.0), outer_top = ring(outer_radius_mm, height_mm);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    faces.emplace_back(outer_bottom + i, outer_bottom + j, outer_top + j);
    faces.emplace_back(outer_bottom + i, outer_top + j, outer_top + i);
  }
  if (tube) {
    const int inner_bottom = ring(inner_radius_mm, 0.0), inner_top = ring(inner_radius_mm, height_mm);
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      faces.emplace_back(inner_bottom + i, inner_top + j, inner_bottom + j);  // facing the axis
      faces.emplace_back(inner_bottom + i, inner_top + i, inner_top + j);
      faces.emplace_back(outer_top + i, outer_top + j, inner_top + j);        // top annulus, up
      faces.emplace_back(outer_top + i, inner_top + j, inner_top + i);
      faces.emplace_back(outer_bottom + i, inner_bottom + j, outer_bottom + j);  // bottom, down
      faces.emplace_back(outer_bottom + i, inner_bottom + i, inner_bottom + j);
    }
  } else {
    const int bottom_centre = static_cast<int>(vertices.size());
    vertices.emplace_back(0.0, 0.0, 0.0);
    vertices.emplace_back(0.0, 0.0, height_mm);
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      faces.emplace_back(bottom_centre, outer_bottom + j, outer_bottom + i);
      faces.emplace_back(bottom_centre + 1, outer_top + i, outer_top + j);
    }
  }
  return mesh_of(vertices, faces);
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::map<std::string, std::string> files_of(const std::filesystem::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file()) files[std::filesystem::relative(entry.path(), folder).string()] = read_text(entry.path());
  }
  return files;
}

std::string pose_json(double angle_deg, double x, double y, double z) {
  const double c = std::cos(angle_deg * M_PI / 180.0), s = std::sin(angle_deg * M_PI / 180.0);
  std::ostringstream out;
  out.precision(17);
  out << "[[" << c << "," << -s << ",0," << x << "],[" << s << "," << c << ",0," << y
      << "],[0,0,1," << z << "],[0,0,0,1]]";
  return out.str();
}

namespace {

std::string slurp_and_remove(const std::filesystem::path& file) {
  const std::string text = read_text(file);
  std::filesystem::remove(file);
  return text;
}

}  // namespace

namespace {

CliResult run_command(std::string command, const std::vector<std::string>& args) {
  TemporaryFolder folder;
  for (const std::string& a : args) command += " '" + a + "'";
  command += " >'" + (folder.path() / "out").string() + "' 2>'" + (folder.path() / "err").string() + "' </dev/null";
  const int status = std::system(command.c_str());
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = slurp_and_remove(folder.path() / "out");
  result.err = slurp_and_remove(folder.path() / "err");
  return result;
}

}  // namespace

CliResult run_cli(const std::vector<std::string>& args) { return run_command(std::string("'") + FEASIFLOW_CLI + "'", args); }

CliResult run_cli_on_ranks(int ranks, const std::vector<std::string>& args) {
  // Open MPI refuses root unless told; CI runs as root.
  const std::string as_root = geteuid() == 0 ? " --allow-run-as-root" : "";
  // `make sanitize` gives the ranks their own LeakSanitizer options (see its Makefile target).
  const char* rank_lsan_options = std::getenv("FEASIFLOW_RANK_LSAN_OPTIONS");
  const std::string rank_env = rank_lsan_options ? " -x 'LSAN_OPTIONS=" + std::string(rank_lsan_options) + "'" : "";
  return run_command("mpirun" + as_root + rank_env + " --oversubscribe -n " + std::to_string(ranks) + " '" + FEASIFLOW_CLI + "'", args);
}

void expect_one_line_error(const CliResult& r, const std::string& must_contain) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(must_contain), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

std::filesystem::path source_path(const std::string& relative) {
  return std::filesystem::path(FEASIFLOW_SOURCE_DIR) / relative;
}

std::string sample_design(const std::string& name) { return source_path("samples/data/assemblies/" + name).string(); }
geometry::Assembly sample_assembly(const std::string& name) { return geometry::read_assembly(sample_design(name)); }
geometry::AssemblyGeometry sample_geometry(const std::string& name) { return geometry::derive_assembly_geometry(sample_assembly(name)); }
std::string shipped_model() { return source_path("samples/data/model").string(); }

}  // namespace feasiflow::test
