#include "geometry/write_obj.h"

#include <sstream>

#include "common/atomic_file.h"

namespace feasiflow::geometry {

void write_obj(const TriangleMesh& mesh, const std::filesystem::path& file, const std::string& comment) {
  std::ostringstream out;
  out.precision(10);
  out << "# " << comment << "\n";
  for (Eigen::Index v = 0; v < mesh.vertices_mm.rows(); ++v) {
    out << "v " << mesh.vertices_mm(v, 0) << ' ' << mesh.vertices_mm(v, 1) << ' ' << mesh.vertices_mm(v, 2) << '\n';
  }
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    out << "f " << mesh.faces(f, 0) + 1 << ' ' << mesh.faces(f, 1) + 1 << ' ' << mesh.faces(f, 2) + 1 << '\n';
  }
  common::write_file_atomically(file, out.str());
}

}  // namespace feasiflow::geometry
