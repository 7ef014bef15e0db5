// Helpers shared by the test suites: temporary folders, analytic meshes, mesh files in any format,
// running the CLI.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "geometry/assembly.h"
#include "geometry/assembly_geometry.h"
#include "geometry/triangle_mesh.h"

namespace feasiflow::test {

// A fresh empty folder under the system temp dir, removed with everything in it on destruction.
class TemporaryFolder {
 public:
  TemporaryFolder();
  ~TemporaryFolder();
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

using geometry::box_mesh;

// The mesh of vertex positions (mm) and triangles (vertex indices).
geometry::TriangleMesh mesh_of(const std::vector<Eigen::Vector3d>& vertices, const std::vector<Eigen::Vector3i>& faces);

// A closed, outward-oriented cylinder of outer_radius_mm along z from z = 0 to height_mm, its
// circle an n-gon whose first vertex lies on +x (first_vertex_deg turns it); with inner_radius_mm
// > 0 a tube, its bore an n-gon too.
geometry::TriangleMesh cylinder_mesh(double outer_radius_mm, double height_mm, int n, double inner_radius_mm = 0.0,
                                     double first_vertex_deg = 0.0);

// Writes mesh with assimp's exporter; format_id is an assimp export id: "obj", "stl" (ASCII),
// "stlb" (binary), "ply", "plyb", "gltf2", "glb2".
void export_mesh(const geometry::TriangleMesh& mesh, const std::filesystem::path& file,
                 const std::string& format_id);

// Reads a scene file with assimp and writes it in another format (an assimp export id: "collada",
// "3mf", "fbx", "glb2"…), nodes, transforms and meshes as they are.
void convert_scene(const std::filesystem::path& from, const std::filesystem::path& to, const std::string& format_id);

void write_text(const std::filesystem::path& file, const std::string& text);
std::string read_text(const std::filesystem::path& file);
// Every file under folder, by path relative to it, with its bytes (to compare two outputs whole).
std::map<std::string, std::string> files_of(const std::filesystem::path& folder);

// A row-major 4×4 pose as JSON text: rotation about z by angle_deg, then translation (mm).
std::string pose_json(double angle_deg, double x, double y, double z);

struct CliResult {
  int exit_code;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs the feasiflow CLI built with the tests with the given arguments.
CliResult run_cli(const std::vector<std::string>& args);

// The same on `ranks` processes under mpirun (--oversubscribe: more ranks than cores).
CliResult run_cli_on_ranks(int ranks, const std::vector<std::string>& args);

// A bad-input error: exit code 2, exactly one line on stderr containing must_contain (the file
// and field), nothing on stdout.
void expect_one_line_error(const CliResult& r, const std::string& must_contain);

// Absolute path of a file in the source tree.
std::filesystem::path source_path(const std::string& relative);

// The shipped sample design samples/data/assemblies/<name> and the shipped model samples/data/model.
std::string sample_design(const std::string& name);
// That design read, and its geometry derived with the default options.
geometry::Assembly sample_assembly(const std::string& name);
geometry::AssemblyGeometry sample_geometry(const std::string& name);
std::string shipped_model();

}  // namespace feasiflow::test
