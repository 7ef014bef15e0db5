#include <gtest/gtest.h>

#include <optional>
#include <tuple>

#include "common/input_error.h"
#include "geometry/load_mesh.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using common::InputError;
using geometry::load_mesh;

// The error load_mesh refuses file with; a failure, and none, when it loads it instead.
std::optional<InputError> refusal(const std::filesystem::path& file, double scale = 1.0) {
  try {
    load_mesh(file, scale);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << file << " was accepted";
  return std::nullopt;
}

class LoadMeshFormat : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

// A 40 mm cube written by assimp's exporter in each format loads back as the same closed solid.
TEST_P(LoadMeshFormat, CubeRoundTrip) {
  const auto& [format_id, extension] = GetParam();
  test::TemporaryFolder folder;
  const auto file = folder.path() / ("cube." + extension);
  test::export_mesh(test::box_mesh({0, 0, 0}, {40, 40, 40}), file, format_id);
  const geometry::TriangleMesh mesh = load_mesh(file);
  EXPECT_EQ(mesh.vertices_mm.rows(), 8);
  EXPECT_EQ(mesh.faces.rows(), 12);
  EXPECT_NEAR(geometry::enclosed_volume(mesh), 64000.0, 1e-6);
  EXPECT_NEAR(geometry::surface_area(mesh), 9600.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Formats, LoadMeshFormat,
                         ::testing::Values(std::make_pair("obj", "obj"), std::make_pair("stl", "stl"),
                                           std::make_pair("stlb", "stl"), std::make_pair("ply", "ply"),
                                           std::make_pair("plyb", "ply"), std::make_pair("gltf2", "gltf"),
                                           std::make_pair("glb2", "glb")),
                         [](const auto& info) { return info.param.first; });

// An inward-oriented, hand-written ASCII STL is re-oriented outward and scaled to mm.
TEST(LoadMesh, HandWrittenAsciiStlIsOrientedOutwardAndScaled) {
  test::TemporaryFolder folder;
  const geometry::TriangleMesh box = test::box_mesh({0, 0, 0}, {1, 2, 3});
  std::string stl = "solid box\n";
  for (Eigen::Index f = 0; f < box.faces.rows(); ++f) {
    stl += " facet normal 0 0 0\n  outer loop\n";
    for (int k : {0, 2, 1}) {  // reversed winding: inward
      const Eigen::RowVector3d p = box.vertices_mm.row(box.faces(f, k));
      stl += "   vertex " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
    }
    stl += "  endloop\n endfacet\n";
  }
  stl += "endsolid box\n";
  test::write_text(folder.path() / "box.stl", stl);
  const geometry::TriangleMesh mesh = load_mesh(folder.path() / "box.stl", 10.0);
  EXPECT_NEAR(geometry::enclosed_volume(mesh), 6000.0, 1e-6);
}

TEST(LoadMesh, MissingFileNamesTheFile) {
  const auto e = refusal("/nonexistent/part.obj");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), "/nonexistent/part.obj");
  EXPECT_NE(std::string(e->what()).find("not found"), std::string::npos);
}

TEST(LoadMesh, MeshWithoutTrianglesIsRejected) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_THROW(load_mesh(folder.path() / "points.obj"), InputError);
}

TEST(LoadMesh, CorruptFileIsRejected) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "broken.ply", "ply\nformat ascii 1.0\nelement vertex 3\nthis is not ply\n");
  EXPECT_THROW(load_mesh(folder.path() / "broken.ply"), InputError);
}

// A text file named .obj is refused in the project's words, never assimp's ("Invalid parameters
// passed to ReadFileFromMemory()").
TEST(LoadMesh, ATextFileNamedObjIsNotAMesh) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "notes.obj", "these are my notes\nnot a mesh\n");
  const auto e = refusal(folder.path() / "notes.obj");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), (folder.path() / "notes.obj").string());
  EXPECT_NE(std::string(e->what()).find("not a mesh"), std::string::npos) << e->what();
  EXPECT_EQ(std::string(e->what()).find("ReadFileFromMemory"), std::string::npos) << e->what();
}

TEST(LoadMesh, NanCoordinateIsRejected) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  const auto e = refusal(folder.path() / "nan.obj");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), (folder.path() / "nan.obj").string());
}

// A mesh 100 km from its origin (in metres, as a survey-placed export would be) is refused: read in
// single precision it would lose its shape.
TEST(LoadMesh, AMeshFarFromItsOriginIsRefused) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "far.obj", "v 100000 0 0\nv 100000.04 0 0\nv 100000 0.04 0\nv 100000 0 0.04\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const auto e = refusal(folder.path() / "far.obj", 1000.0);
  ASSERT_TRUE(e);
  EXPECT_NE(std::string(e->what()).find("farther than 1 km"), std::string::npos) << e->what();
}

// Triangles of collinear corners have no area: a mesh of only such is refused rather than read as
// a part without surfaces.
TEST(LoadMesh, OnlyCollinearTrianglesAreRefused) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "line.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n");
  const auto e = refusal(folder.path() / "line.obj");
  ASSERT_TRUE(e);
  EXPECT_NE(std::string(e->what()).find("no area"), std::string::npos) << e->what();
}

// Headers whose counts the file does not hold: assimp would abort (OFF) or allocate gigabytes and
// hang (PLY); each is refused in milliseconds, naming the file and the header.
// A GLB's header and chunk lengths are checked against the file before assimp, which allocates a
// chunk's claimed length first: a JSON chunk claiming 2 GB (the fuzzer's 575-byte file, kept in
// tests/fuzz/regressions/load_mesh), a header claiming more than the file or too little for a
// chunk, a chunk header cut short.
TEST(LoadMesh, GlbChunksClaimingMoreThanTheFileHoldsAreRefused) {
  test::TemporaryFolder folder;
  const auto u32 = [](std::uint32_t v) {
    std::string b(4, '\0');
    for (int i = 0; i < 4; ++i) b[static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xff);
    return b;
  };
  const std::string json = R"({"asset":{"version":"2.0"}} )";  // 28 bytes: padded to 4 already
  const auto glb = [&](std::uint32_t length, std::uint32_t chunk) { return "glTF" + u32(2) + u32(length) + u32(chunk) + "JSON" + json; };
  const std::uint32_t whole = 12 + 8 + static_cast<std::uint32_t>(json.size());
  std::vector<std::tuple<std::string, std::string, std::string>> hostile{
      {"json_chunk_of_2_gb.glb", glb(whole, 0x800001dbu), "chunk at byte 12"},
      {"longer_than_the_file.glb", glb(whole + 100, static_cast<std::uint32_t>(json.size())), "header"},
      {"second_chunk_header_cut_short.glb", glb(whole + 4, static_cast<std::uint32_t>(json.size())) + u32(0), "chunk at byte 48"},
      // A header length of 12 would skip the walk, and assimp reads the first chunk anyway.
      {"header_length_without_chunks.glb", glb(12, 0x800001dbu), "header"},
      {"header_cut_short.gltf", "glTF" + u32(2), "header"}};
  // Extents inside the JSON, which assimp copies without checking: an accessor of 3 floats from
  // byte 4 of a view of 12 bytes (the fuzzer's GLB did so by 5 bytes), a view past its buffer, a
  // buffer longer than the BIN chunk.
  const auto with_bin = [&](const std::string& document) {
    std::string j = document;
    while (j.size() % 4) j += ' ';
    const std::string bin(12, '\0');
    return "glTF" + u32(2) + u32(static_cast<std::uint32_t>(12 + 8 + j.size() + 8 + bin.size())) + u32(static_cast<std::uint32_t>(j.size())) +
           "JSON" + j + u32(12) + std::string("BIN\0", 4) + bin;
  };
  const std::string asset = R"("asset":{"version":"2.0"},)";
  const std::vector<std::tuple<std::string, std::string, std::string>> extents{
      {"accessor_past_its_view.glb",
       with_bin("{" + asset + R"("buffers":[{"byteLength":12}],"bufferViews":[{"buffer":0,"byteLength":12}],)" +
                R"("accessors":[{"bufferView":0,"byteOffset":4,"count":1,"type":"VEC3","componentType":5126}]})"),
       "accessors[0]"},
      {"view_past_its_buffer.glb",
       with_bin("{" + asset + R"("buffers":[{"byteLength":12}],"bufferViews":[{"buffer":0,"byteOffset":8,"byteLength":8}]})"), "bufferViews[0]"},
      {"buffer_longer_than_the_bin_chunk.glb", with_bin("{" + asset + R"("buffers":[{"byteLength":4096}]})"), "buffers[0].byteLength"}};
  hostile.insert(hostile.end(), extents.begin(), extents.end());
  for (const auto& [name, bytes, field] : hostile) {
    test::write_text(folder.path() / name, bytes);
    if (const auto e = refusal(folder.path() / name)) {
      EXPECT_EQ(e->file(), (folder.path() / name).string());
      EXPECT_EQ(e->field(), field) << name << ": " << e->what();
    }
  }
}

TEST(LoadMesh, HeadersClaimingMoreThanTheFileHoldsAreRefused) {
  test::TemporaryFolder folder;
  const std::string tetra_vertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  const std::string tetra_faces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::vector<std::pair<std::string, std::string>> hostile{
      {"million_faces.off", "OFF\n4 1000000 0\n" + tetra_vertices + "3 0 1 2\n"},
      {"two_faces_short.off", "OFF\n4 5 0\n" + tetra_vertices + tetra_faces},
      {"huge_count.ply", "ply\nformat ascii 1.0\nelement vertex 400000000\nproperty float x\nproperty float y\nproperty float z\n"
                         "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"short.ply", "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      // Bodies that do not fit their headers, which assimp misreads and aborts on: a face of 255
      // corners, a word that is no number, a face naming a vertex past the last.
      {"face_of_255_corners.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                  "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n255 0 1 2\n"},
      {"no_number.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                        "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n\xcd 0 1 2\n"},
      {"corner_past_the_last_vertex.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                          "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"},
      // "end_header" only inside other lines: assimp's reader never returns on this one.
      {"no_end_header_line.ply", "ply\nformat ascii 1.0end_header\nelement vertex 3\nproperty float x\nproperty float y\n"
                                 "property float z\nend_heade3\n0 0 0\n1 0 0\n0 1 0\n"}};
  for (const auto& [name, text] : hostile) {
    test::write_text(folder.path() / name, text);
    if (const auto e = refusal(folder.path() / name)) {
      EXPECT_EQ(e->file(), (folder.path() / name).string());
      const std::string what = e->what();  // the header, or the element whose data does not fit it
      EXPECT_TRUE(what.find("header") != std::string::npos || what.find("element") != std::string::npos) << what;
    }
  }
  test::write_text(folder.path() / "tetra.off", "OFF\n4 4 6\n" + tetra_vertices + tetra_faces);
  EXPECT_EQ(load_mesh(folder.path() / "tetra.off").faces.rows(), 4);
  // Windows line ends after end_header are a whole line too.
  test::write_text(folder.path() / "tetra.ply", "ply\r\nformat ascii 1.0\r\nelement vertex 4\r\nproperty float x\r\nproperty float y\r\n"
                                               "property float z\r\nelement face 4\r\nproperty list uchar int vertex_indices\r\nend_header\r\n" +
                                                   tetra_vertices + tetra_faces);
  EXPECT_EQ(load_mesh(folder.path() / "tetra.ply").faces.rows(), 4);
}

}  // namespace
}  // namespace feasiflow
