#include "geometry/load_mesh.h"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <minizip/unzip.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <functional>
#include <array>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "common/limits.h"
#include "geometry/assembly.h"
#include "geometry/internal/assimp_scene.h"
#include "geometry/internal/file_bytes.h"
#include "geometry/internal/cgal_surface_mesh.h"
#include "geometry/internal/gltf_file.h"

namespace feasiflow::geometry {

using common::InputError;
using internal::file_bytes;
using internal::lower_case_extension;

namespace PMP = CGAL::Polygon_mesh_processing;

SurfaceMesh to_surface_mesh(const TriangleMesh& mesh) {
  SurfaceMesh out;
  std::vector<SurfaceMesh::Vertex_index> handles(mesh.vertices_mm.rows());
  for (Eigen::Index v = 0; v < mesh.vertices_mm.rows(); ++v) {
    handles[v] = out.add_vertex(
        CgalPoint(mesh.vertices_mm(v, 0), mesh.vertices_mm(v, 1), mesh.vertices_mm(v, 2)));
  }
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    out.add_face(handles[mesh.faces(f, 0)], handles[mesh.faces(f, 1)], handles[mesh.faces(f, 2)]);
  }
  return out;
}

TriangleMesh to_triangle_mesh(const SurfaceMesh& mesh) {
  TriangleMesh out;
  out.vertices_mm.resize(mesh.number_of_vertices(), 3);
  std::vector<int> index(mesh.num_vertices(), -1);
  int next = 0;
  for (auto v : mesh.vertices()) {
    const CgalPoint& p = mesh.point(v);
    out.vertices_mm.row(next) << p.x(), p.y(), p.z();
    index[v.idx()] = next++;
  }
  out.faces.resize(mesh.number_of_faces(), 3);
  int f_out = 0;
  for (auto f : mesh.faces()) {
    int corner = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      out.faces(f_out, corner++) = index[v.idx()];
    }
    ++f_out;
  }
  return out;
}

namespace {

struct PlyProperty {
  bool list = false;
  std::string count_type;  // a list's
  std::string type;        // the value's (a list's items')
  std::string name;
};
struct PlyElement {
  std::string name;
  std::int64_t count = 0;
  std::vector<PlyProperty> properties;
};

std::size_t ply_type_size(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "double" || type == "float64") return 8;
  return 4;
}

// One binary value of type at bytes[at] (the caller checked that it lies inside bytes).
double ply_binary_value(const std::string& bytes, std::size_t at, const std::string& type, bool big_endian) {
  const std::size_t n = ply_type_size(type);
  std::array<unsigned char, 8> raw{};
  for (std::size_t i = 0; i < n; ++i) raw[i] = static_cast<unsigned char>(bytes[at + (big_endian ? n - 1 - i : i)]);
  std::uint64_t u = 0;
  for (std::size_t i = 0; i < n; ++i) u |= static_cast<std::uint64_t>(raw[i]) << (8 * i);
  const bool is_signed = type == "char" || type == "int8" || type == "short" || type == "int16" || type == "int" || type == "int32";
  if (type == "float" || type == "float32") {
    float f = 0;
    const auto bits = static_cast<std::uint32_t>(u);
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }
  if (type == "double" || type == "float64") {
    double d = 0;
    std::memcpy(&d, &u, sizeof d);
    return d;
  }
  if (is_signed && n < 8 && (u >> (8 * n - 1)) != 0) return static_cast<double>(static_cast<std::int64_t>(u) - (std::int64_t{1} << (8 * n)));
  return static_cast<double>(u);
}

// assimp reads a PLY body by its header and trusts what it reads: a face list of 0 or 255 indices,
// a word that is no number, a body shorter or longer than the header says make it misread the
// faces and abort in its triangulation. Walked here first, element by element: every value a
// number, every face a list of at least 3 indices below the vertex count, and the body exactly as
// long as the header says (binary) or holding one line per element (ASCII). The vertex element
// must have x, y and z.
void check_ply_body(const std::filesystem::path& file, const std::string& bytes, std::size_t body, const std::string& format,
                    const std::vector<PlyElement>& elements) {
  const auto refuse = [&](const std::string& field, const std::string& what) { throw InputError(file.string(), field, "cannot read mesh: " + what); };
  std::int64_t vertices = 0;
  for (const PlyElement& e : elements) {
    if (e.name != "vertex") continue;
    vertices = e.count;
    for (const char* axis : {"x", "y", "z"}) {
      if (std::none_of(e.properties.begin(), e.properties.end(), [&](const PlyProperty& p) { return !p.list && p.name == axis; })) {
        refuse("element vertex", std::string("no property ") + axis);
      }
    }
  }
  const auto is_index_list = [](const PlyElement& e, const PlyProperty& p) {
    return e.name == "face" && p.list && (p.name == "vertex_indices" || p.name == "vertex_index");
  };
  const auto check_face = [&](const PlyElement& e, std::int64_t item, double length, const std::function<double(double)>& index_at) {
    if (length < 3 || length > 1000) refuse("element face " + std::to_string(item), "a face of " + std::to_string(static_cast<long long>(length)) + " corners");
    for (double k = 0; k < length; ++k) {
      const double index = index_at(k);
      if (!(index >= 0) || index >= static_cast<double>(vertices) || index != std::floor(index)) {
        refuse("element " + e.name + " " + std::to_string(item), "a corner index that names no vertex");
      }
    }
  };
  if (format == "ascii") {
    std::istringstream text(bytes.substr(body));
    std::string line;
    for (const PlyElement& e : elements) {
      for (std::int64_t item = 0; item < e.count; ++item) {
        do {
          if (!std::getline(text, line)) refuse("element " + e.name, "the file ends before its " + std::to_string(e.count) + " lines");
        } while (line.find_first_not_of(" \t\r") == std::string::npos);
        std::vector<double> values;
        std::istringstream words(line);
        std::string word;
        while (words >> word) {
          char* stop = nullptr;
          const double v = std::strtod(word.c_str(), &stop);
          if (stop == word.c_str() || *stop != '\0') refuse("element " + e.name + " " + std::to_string(item), "'" + word + "' is no number");
          values.push_back(v);
        }
        std::size_t at = 0;
        for (const PlyProperty& p : e.properties) {
          if (at >= values.size()) refuse("element " + e.name + " " + std::to_string(item), "fewer values than its properties");
          if (!p.list) {
            ++at;
            continue;
          }
          const double length = values[at++];
          if (!(length >= 0) || length != std::floor(length) || length > static_cast<double>(values.size() - at)) {
            refuse("element " + e.name + " " + std::to_string(item), "a list longer than its line");
          }
          if (is_index_list(e, p)) check_face(e, item, length, [&](double k) { return values[at + static_cast<std::size_t>(k)]; });
          at += static_cast<std::size_t>(length);
        }
        if (at != values.size()) refuse("element " + e.name + " " + std::to_string(item), "more values than its properties");
      }
    }
    return;
  }
  const bool big_endian = format == "binary_big_endian";
  std::size_t at = body;
  const auto need = [&](std::size_t n, const PlyElement& e) {
    if (n > bytes.size() - at) refuse("element " + e.name, "the file ends inside it");
  };
  for (const PlyElement& e : elements) {
    for (std::int64_t item = 0; item < e.count; ++item) {
      for (const PlyProperty& p : e.properties) {
        if (!p.list) {
          need(ply_type_size(p.type), e);
          at += ply_type_size(p.type);
          continue;
        }
        need(ply_type_size(p.count_type), e);
        const double length = ply_binary_value(bytes, at, p.count_type, big_endian);
        at += ply_type_size(p.count_type);
        if (!(length >= 0)) refuse("element " + e.name + " " + std::to_string(item), "a list of negative length");
        const std::size_t item_size = ply_type_size(p.type);
        if (length > static_cast<double>((bytes.size() - at) / item_size)) refuse("element " + e.name, "the file ends inside it");
        const auto n = static_cast<std::size_t>(length);
        if (is_index_list(e, p)) {
          check_face(e, item, length, [&](double k) { return ply_binary_value(bytes, at + static_cast<std::size_t>(k) * item_size, p.type, big_endian); });
        }
        at += n * item_size;
      }
    }
  }
  if (at != bytes.size()) refuse("", std::to_string(bytes.size() - at) + " bytes after the last element the header announces");
}

// assimp 5.2 trusts the element counts of a PLY or OFF header: a PLY header without "end_header"
// never returns, a count far beyond the file's size allocates gigabytes or hangs, and an OFF file
// holding fewer faces than its header says aborts the process. Refused first: counts that the
// file's bytes cannot hold (at least one byte per PLY element; an OFF vertex line takes 6, a face
// line 8), and ASCII PLY and OFF files with fewer data lines than their counts announce.
void check_header_counts(const std::filesystem::path& file, const std::string& extension) {
  if (extension != ".ply" && extension != ".off") return;
  std::error_code ec;
  const auto size = static_cast<double>(std::filesystem::file_size(file, ec));
  const auto refuse = [&](const std::string& field, const std::string& what) { throw InputError(file.string(), field, "cannot read mesh: " + what); };
  if (extension == ".ply") {
    std::ifstream in(file, std::ios::binary);
    std::string head(1 << 16, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    // The header ends at a line that is exactly "end_header": assimp's reader, given "end_header"
    // inside another line (or a misspelt one), seeks back and forth without end.
    std::size_t end = std::string::npos;
    for (std::size_t at = head.find("\nend_header"); at != std::string::npos; at = head.find("\nend_header", at + 1)) {
      const std::size_t after = at + 11;
      if (after < head.size() && (head[after] == '\n' || (head[after] == '\r' && after + 1 < head.size() && head[after + 1] == '\n'))) {
        end = at + 1;
        break;
      }
    }
    if (head.rfind("ply", 0) != 0 || end == std::string::npos) refuse("", "PLY header without 'ply' … an 'end_header' line");
    // A header is ASCII text: a NUL or other byte inside a name makes assimp read another name
    // than the one checked here, and then misread the data.
    const auto odd = std::find_if(head.begin(), head.begin() + static_cast<std::ptrdiff_t>(end), [](unsigned char c) {
      return (c < 0x20 || c > 0x7e) && c != '\n' && c != '\r' && c != '\t';
    });
    if (odd != head.begin() + static_cast<std::ptrdiff_t>(end)) {
      refuse("header line " + std::to_string(1 + std::count(head.begin(), odd, '\n')), "a byte that is no printable ASCII");
    }
    std::istringstream lines(head.substr(0, end));
    std::string line, format;
    std::vector<PlyElement> elements;
    // Every header line well formed too: assimp passes over a line it does not know (a misspelt
    // property) and then misreads the data, crashing or never returning.
    static const std::set<std::string> types{"char",  "uchar",  "short",  "ushort", "int",    "uint",    "float",   "double",
                                             "int8",  "uint8",  "int16",  "uint16", "int32",  "uint32",  "float32", "float64"};
    for (int number = 1; std::getline(lines, line); ++number) {
      std::istringstream words(line);
      std::string keyword, element, a, b, extra;
      double count = 0;
      words >> keyword;
      if (keyword == "format") {
        if (!(words >> a >> b) || (a != "ascii" && a != "binary_little_endian" && a != "binary_big_endian") || b != "1.0" || (words >> extra)) {
          refuse("header line " + std::to_string(number), "format must be ascii, binary_little_endian or binary_big_endian 1.0");
        }
        format = a;
      } else if (keyword == "property") {
        const bool list = (words >> a) && a == "list";
        PlyProperty property{list, "", "", ""};
        if (list && (words >> a)) property.count_type = a;
        if ((list && property.count_type.empty()) || types.count(a) == 0 || !(words >> b) || (list && (types.count(b) == 0 || !(words >> property.name))) ||
            (words >> extra) || elements.empty()) {
          refuse("header line " + std::to_string(number), "expected 'property <type> <name>' or 'property list <type> <type> <name>' after an element");
        }
        property.type = list ? b : a;
        if (!list) property.name = b;
        elements.back().properties.push_back(property);
      } else if (!keyword.empty() && keyword != "element" && keyword != "comment" && keyword != "obj_info" && !(keyword == "ply" && number == 1)) {
        refuse("header line " + std::to_string(number), "'" + keyword + "' is no PLY header keyword");
      }
      if (keyword != "element") continue;
      if (!(words >> element >> count) || count < 0 || count > size) {
        refuse("element " + element, "the header's count exceeds what the file's " + std::to_string(static_cast<long long>(size)) + " bytes can hold");
      }
      if (element == "face") common::check_limit("mesh_triangles", static_cast<std::int64_t>(count), file.string(), "element face", "the header's face count");
      elements.push_back({element, static_cast<std::int64_t>(count), {}});
    }
    const std::size_t body = head.find('\n', end) + 1;
    check_ply_body(file, file_bytes(file), body, format, elements);
    return;
  }
  // OFF: "OFF" (its counts on the same line or the next), then a vertex line per vertex and a face
  // line per face; '#' starts a comment.
  std::ifstream text(file);
  std::string line;
  std::vector<double> counts;
  std::size_t data_lines = 0;
  bool seen_keyword = false;
  while (std::getline(text, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string word;
    if (!(words >> word)) continue;
    if (!seen_keyword) {
      seen_keyword = true;
      if (word.find("OFF") == std::string::npos) refuse("header", "no OFF keyword");
      if (!(words >> word)) continue;
    }
    if (counts.empty()) {
      do {
        try {
          counts.push_back(std::stod(word));
        } catch (const std::exception&) {
          refuse("header", "'" + word + "' is no count");
        }
      } while (words >> word);
      if (counts.size() < 2 || counts[0] < 0 || counts[1] < 0 || 6.0 * counts[0] + 8.0 * counts[1] > size) {
        refuse("header", "its counts exceed what the file's " + std::to_string(static_cast<long long>(size)) + " bytes can hold");
      }
      common::check_limit("mesh_triangles", static_cast<std::int64_t>(counts[1]), file.string(), "header", "the header's face count");
      continue;
    }
    ++data_lines;
  }
  if (counts.size() < 2) refuse("header", "no vertex and face counts");
  if (static_cast<double>(data_lines) < counts[0] + counts[1]) {
    refuse("header", "it announces " + std::to_string(static_cast<long long>(counts[0])) + " vertices and " +
                         std::to_string(static_cast<long long>(counts[1])) + " faces, the file holds " + std::to_string(data_lines) + " lines");
  }
}

// assimp 5.2, built with its assertions on as Debian's is, aborts the process on a 3MF archive
// whose model part does not decompress, or whose _rels/.rels names a part it lacks. Refused first:
// a zip archive (a 3MF, a zipped COLLADA file, any file minizip opens as one, whatever its name:
// assimp also picks its readers by content) with an entry that does not read back whole, at its
// recorded size and checksum, through minizip (assimp's own zip reader).
void check_zip_entries(const std::filesystem::path& file, const std::string& extension) {
  std::array<char, 4> signature{};
  std::ifstream(file, std::ios::binary).read(signature.data(), signature.size());
  const auto refuse = [&](const std::string& what) { throw InputError(file.string(), "", "cannot read mesh: damaged zip archive: " + what); };
  // Minizip finds an archive by its directory at the end of the file, so a GLB or OBJ with a zip
  // behind it is one too, and assimp's 3MF reader, tried when the file's own reader fails, opens it.
  const std::unique_ptr<void, int (*)(unzFile)> zip(unzOpen(file.string().c_str()), unzClose);
  if (!zip) {
    if (extension == ".3mf" || std::string(signature.data(), signature.size()) == std::string("PK\x03\x04", 4)) refuse("not a zip archive");
    return;
  }
  std::vector<char> buffer(1 << 16);
  std::set<std::string> entries;
  std::string relationships;  // _rels/.rels, the package's root relationships (3MF)
  int status = unzGoToFirstFile(zip.get());
  for (; status == UNZ_OK; status = unzGoToNextFile(zip.get())) {
    unz_file_info info{};
    std::array<char, 256> name{};
    if (unzGetCurrentFileInfo(zip.get(), &info, name.data(), name.size() - 1, nullptr, 0, nullptr, 0) != UNZ_OK ||
        unzOpenCurrentFile(zip.get()) != UNZ_OK) {
      refuse("an entry cannot be opened");
    }
    const std::string entry = name.data();
    entries.insert(entry);
    uLong total = 0;
    int read = 0;
    while ((read = unzReadCurrentFile(zip.get(), buffer.data(), static_cast<unsigned>(buffer.size()))) > 0) {
      if (entry == "_rels/.rels" && relationships.size() < (1u << 20)) relationships.append(buffer.data(), static_cast<std::size_t>(read));
      total += static_cast<uLong>(read);
    }
    const int closed = unzCloseCurrentFile(zip.get());
    if (read < 0 || closed != UNZ_OK || total != info.uncompressed_size) refuse("entry '" + entry + "' does not decompress");
  }
  if (status != UNZ_END_OF_LIST_OF_FILE) refuse("its directory is damaged");
  // assimp's 3MF reader opens the parts that _rels/.rels names and asserts (aborting the process)
  // when one is missing: each must be an entry of the archive.
  if (extension != ".3mf" && entries.count("_rels/.rels") == 0) return;
  if (entries.count("_rels/.rels") == 0) refuse("a 3MF package without _rels/.rels");
  std::size_t targets = 0;
  for (std::size_t at = relationships.find("Target=\""); at != std::string::npos; at = relationships.find("Target=\"", at + 1)) {
    const std::size_t begin = at + 8, end = relationships.find('"', begin);
    if (end == std::string::npos) refuse("_rels/.rels is cut short");
    std::string target = relationships.substr(begin, end - begin);
    if (!target.empty() && target[0] == '/') target.erase(0, 1);
    if (entries.count(target) == 0) refuse("_rels/.rels names '" + target + "', which the archive does not hold");
    ++targets;
  }
  if (targets == 0) refuse("_rels/.rels names no part");
}


// Exporters in the wild write files that assimp 5.2 refuses although their content is plain; the
// bytes repaired, or nothing when the file needs no repair:
//  - a GLB whose JSON chunk is not padded to 4 bytes (trimesh writes such files): padded with
//    spaces, as the glTF specification asks;
//  - an OBJ with lines that are no OBJ statement ("face count = 30" reads as a face): dropped.
std::optional<std::string> repaired_bytes(const std::filesystem::path& file, const std::string& extension) {
  if (extension == ".glb") return internal::glb_with_padded_json(file_bytes(file));
  if (extension == ".obj") {
    static const std::set<std::string> statements{"v", "vt", "vn", "vp", "f", "l", "p", "o", "g", "s", "usemtl", "mtllib", "cstype",
                                                  "deg", "curv", "curv2", "surf", "parm", "trim", "hole", "end", "mg", "bevel",
                                                  "c_interp", "d_interp", "lod", "shadow_obj", "trace_obj"};
    const std::string bytes = file_bytes(file);
    const auto statement = [&](const std::string& line) {
      std::istringstream words(line);
      std::string first;
      words >> first;
      return first.empty() || first[0] == '#' || statements.count(first) > 0;
    };
    std::istringstream in(bytes);
    std::string line, out;
    bool dropped = false;
    while (std::getline(in, line)) {
      if (!statement(line)) {
        dropped = true;
        break;
      }
    }
    if (!dropped) return std::nullopt;  // most files: no copy
    in.clear();
    in.str(bytes);
    while (std::getline(in, line)) {
      if (statement(line)) out += line + "\n";
    }
    return out;
  }
  return std::nullopt;
}

// assimp's reason without the file's name, which the error names already ("Failed to determine STL
// storage representation for f.stl." → "failed to determine STL storage representation").
std::string assimp_reason(std::string reason, const std::string& name) {
  for (const std::string& repeat : {" for " + name, " in " + name, name}) {
    for (std::size_t at; (at = reason.find(repeat)) != std::string::npos;) reason.erase(at, repeat.size());
  }
  while (!reason.empty() && (reason.back() == '.' || reason.back() == ' ' || reason.back() == '\n')) reason.pop_back();
  if (!reason.empty()) reason[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(reason[0])));
  return reason.empty() ? "assimp gives no reason" : reason;
}

}  // namespace

const aiScene* read_assimp_scene(Assimp::Importer& importer, const std::filesystem::path& file, bool pretransform) {
  const std::string name = file.string();
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw InputError(name, "", "is a folder, not a mesh file");
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(name, "", "mesh file not found");
  const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(file, ec));
  common::check_limit("mesh_file_mb", (bytes + (1 << 20) - 1) >> 20, name, "", "the file's size in MiB");
  const std::string extension = lower_case_extension(file);
  check_header_counts(file, extension);
  check_zip_entries(file, extension);
  internal::check_gltf_extents(file);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Validation first: assimp's readers pass on what they misread (faces without indices, indices
  // past the vertices), and its later steps crash on that instead of refusing the file.
  const unsigned steps = aiProcess_ValidateDataStructure | aiProcess_Triangulate | (pretransform ? static_cast<unsigned>(aiProcess_PreTransformVertices) : 0u) |
                         aiProcess_SortByPType | aiProcess_JoinIdenticalVertices;
  const std::optional<std::string> repaired = repaired_bytes(file, extension);
  // Nothing left once the lines that are no OBJ statement are dropped: a text file by that name.
  if (repaired && repaired->find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InputError(name, "", "not a mesh: no line of it is an OBJ statement (v, f, …)");
  }
  const aiScene* scene = repaired ? importer.ReadFileFromMemory(repaired->data(), repaired->size(), steps, extension.substr(1).c_str())
                                  : importer.ReadFile(name, steps);
  if (scene == nullptr || scene->mNumMeshes == 0) {
    throw InputError(name, "", "cannot read it as a mesh (" + (extension.empty() ? std::string("no extension") : extension.substr(1)) + "): " +
                                   (scene == nullptr ? assimp_reason(importer.GetErrorString(), name) : "no meshes"));
  }
  return scene;
}

void append_assimp_mesh(const aiMesh& mesh, const Eigen::Matrix3d& linear_to_mm, const std::filesystem::path& file, const std::string& field,
                        std::vector<std::array<double, 3>>& points, std::vector<std::array<std::size_t, 3>>& triangles) {
  const std::size_t base = points.size();
  for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
    const aiVector3D& p = mesh.mVertices[v];
    const Eigen::Vector3d q = linear_to_mm * Eigen::Vector3d(p.x, p.y, p.z);
    if (!q.allFinite()) throw InputError(file.string(), (field.empty() ? "" : field + ", ") + "vertex " + std::to_string(v), "coordinate is NaN or Inf");
    points.push_back({q.x(), q.y(), q.z()});
  }
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices == 3) triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
  }
}

TriangleMesh mesh_from_soup(std::vector<std::array<double, 3>> xyz, std::vector<std::array<std::size_t, 3>> triangles,
                            const std::filesystem::path& file, const std::string& field) {
  if (triangles.empty()) throw InputError(file.string(), field, "mesh has no triangles");
  common::check_limit("mesh_triangles", static_cast<std::int64_t>(triangles.size()), file.string(), field, "the mesh's triangle count");
  const std::string where = field.empty() ? "" : field + ", ";
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (const std::size_t v : triangles[t]) {
      if (v >= xyz.size()) throw InputError(file.string(), where + "face " + std::to_string(t), "refers to a vertex the mesh does not have");
    }
  }
  // repair_polygon_soup cannot shorten fixed-size polygons, so it keeps a triangle with a corner
  // twice (by index, or by position once it merges duplicate points), and orienting the soup then
  // never returns. Such a triangle has no area: dropped first.
  triangles.erase(std::remove_if(triangles.begin(), triangles.end(),
                                 [&](const std::array<std::size_t, 3>& t) {
                                   return xyz[t[0]] == xyz[t[1]] || xyz[t[1]] == xyz[t[2]] || xyz[t[0]] == xyz[t[2]];
                                 }),
                  triangles.end());
  std::vector<CgalPoint> points;
  points.reserve(xyz.size());
  for (const auto& p : xyz) {
    if (std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])}) > kMaxCoordinateMm) {
      throw InputError(file.string(), where + "vertex " + std::to_string(points.size()),
                       "farther than 1 km (1e6 mm) from the origin, where single precision loses the geometry: move the mesh nearer its origin");
    }
    points.emplace_back(p[0], p[1], p[2]);
  }
  // A triangle of three collinear corners has no area and no normal: a mesh of only such gives a
  // part without surfaces (exact predicate, so that thin slivers stay).
  triangles.erase(std::remove_if(triangles.begin(), triangles.end(),
                                 [&](const std::array<std::size_t, 3>& t) { return CGAL::collinear(points[t[0]], points[t[1]], points[t[2]]); }),
                  triangles.end());
  if (triangles.empty()) throw InputError(file.string(), field, "mesh has only degenerate triangles (no area)");
  PMP::repair_polygon_soup(points, triangles);
  if (triangles.empty()) throw InputError(file.string(), field, "mesh has only degenerate triangles");
  PMP::orient_polygon_soup(points, triangles);
  SurfaceMesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, triangles, mesh);
  if (CGAL::is_closed(mesh)) PMP::orient_to_bound_a_volume(mesh);
  return to_triangle_mesh(mesh);
}

TriangleMesh load_mesh(const std::filesystem::path& file, double scale) {
  Assimp::Importer importer;
  const aiScene* scene = read_assimp_scene(importer, file, true);
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<std::size_t, 3>> triangles;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    append_assimp_mesh(*scene->mMeshes[m], scale * Eigen::Matrix3d::Identity(), file, "", points, triangles);
  }
  return mesh_from_soup(std::move(points), std::move(triangles), file, "");
}

}  // namespace feasiflow::geometry
