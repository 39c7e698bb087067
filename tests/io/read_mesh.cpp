// Tests of meshmorph/io/read_mesh.h: every format reads back what was written, polygons are
// triangulated with a note, and every kind of bad file is an IoError that names the file.

#include "meshmorph/io/read_mesh.h"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>

#include "meshmorph/error.h"
#include "meshmorph/io/write_mesh.h"
#include "meshmorph/validate/validate_mesh.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

using test::canonical_faces;
using test::TempDir;
using test::write_text;

// Runs read_mesh and expects an IoError whose message names the file.
void expect_io_error_naming(const std::string& path) {
  try {
    const ReadMeshResult result = read_mesh(path);
    ADD_FAILURE() << "read_mesh(" << path << ") returned " << result.mesh.V.rows() << " vertices and "
                  << result.mesh.F.rows() << " faces instead of throwing IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << "message does not name the file: " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "read_mesh(" << path << ") threw " << typeid(e).name() << " (" << e.what()
                  << ") instead of IoError";
  }
}

// The child side of expect_io_error_naming_bounded: reads under limits, reports on stderr, exits 0
// only for an IoError that names the file.
[[noreturn]] void read_under_limits(const std::string& path) {
  alarm(5);
#ifndef __SANITIZE_ADDRESS__
  rlimit limit;
  limit.rlim_cur = limit.rlim_max = rlim_t{1} << 30;
  setrlimit(RLIMIT_AS, &limit);
#endif
  int status = 0;
  try {
    const ReadMeshResult result = read_mesh(path);
    std::fprintf(stderr, "returned %ld vertices and %ld faces instead of throwing IoError\n",
                 static_cast<long>(result.mesh.V.rows()), static_cast<long>(result.mesh.F.rows()));
    status = 1;
  } catch (const IoError& e) {
    if (std::string(e.what()).find(path) == std::string::npos) {
      std::fprintf(stderr, "the message does not name the file: %s\n", e.what());
      status = 2;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "threw %s (%s) instead of IoError\n", typeid(e).name(), e.what());
    status = 3;
  }
  std::fflush(stderr);
  std::_Exit(status);
}

// expect_io_error_naming in a child process limited in time (and, outside sanitizer builds, in
// address space): a reader that loops or allocates without end on a bad file then fails this test
// instead of stalling the suite or exhausting the machine.
void expect_io_error_naming_bounded(const std::string& path) {
  EXPECT_EXIT(read_under_limits(path), ::testing::ExitedWithCode(0), "")
      << "read_mesh(" << path << ") must fail with an IoError naming the file within 5 s and 1 GiB";
}

class ReadMeshRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(ReadMeshRoundTrip, KeepsVertexOrderFacesAndPositionsToFloatPrecision) {
  TempDir dir;
  const TriangleMesh sphere = test::icosphere(2);
  const std::string path = dir.file("sphere." + GetParam());
  write_mesh(path, sphere.V, sphere.F);
  const ReadMeshResult read = read_mesh(path);
  ASSERT_EQ(read.mesh.V.rows(), sphere.V.rows());
  ASSERT_EQ(read.mesh.F.rows(), sphere.F.rows());
  EXPECT_EQ(read.mesh.F, sphere.F);  // same faces in the same order, same corner order
  EXPECT_LE((read.mesh.V - sphere.V).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_EQ(read.polygons_triangulated, 0u);
  EXPECT_TRUE(read.notes.empty());
}

INSTANTIATE_TEST_SUITE_P(TextFormats, ReadMeshRoundTrip, ::testing::Values("off", "obj", "ply"));

TEST(ReadMesh, StlRoundTripKeepsTheSurfaceToFloatPrecision) {
  // STL stores loose triangles, so the reader merges corners by position: vertex numbering may
  // change, but the vertex count, the positions and the oriented faces must come back.
  TempDir dir;
  const TriangleMesh sphere = test::icosphere(2);
  const std::string path = dir.file("sphere.stl");
  write_mesh(path, sphere.V, sphere.F);
  const ReadMeshResult read = read_mesh(path);
  ASSERT_EQ(read.mesh.V.rows(), sphere.V.rows());
  ASSERT_EQ(read.mesh.F.rows(), sphere.F.rows());

  std::vector<int> to_original(static_cast<std::size_t>(read.mesh.V.rows()), -1);
  std::vector<int> hits(static_cast<std::size_t>(sphere.V.rows()), 0);
  for (Eigen::Index i = 0; i < read.mesh.V.rows(); ++i) {
    Eigen::Index nearest = 0;
    const double distance = (sphere.V.rowwise() - read.mesh.V.row(i)).rowwise().norm().minCoeff(&nearest);
    EXPECT_LE(distance, 1e-6) << "read vertex " << i << " is not at an input vertex";
    to_original[static_cast<std::size_t>(i)] = static_cast<int>(nearest);
    ++hits[static_cast<std::size_t>(nearest)];
  }
  for (std::size_t v = 0; v < hits.size(); ++v) EXPECT_EQ(hits[v], 1) << "input vertex " << v;

  MatrixX3i renumbered = read.mesh.F;
  for (Eigen::Index f = 0; f < renumbered.rows(); ++f)
    for (int k = 0; k < 3; ++k) renumbered(f, k) = to_original[static_cast<std::size_t>(renumbered(f, k))];
  EXPECT_EQ(canonical_faces(renumbered), canonical_faces(sphere.F));
}

TEST(ReadMesh, KeepsVertexOrderAndExactSmallCoordinatesFromAHandWrittenOff) {
  TempDir dir;
  const std::string path = dir.file("tetra.off");
  write_text(path, "OFF\n4 4 0\n0 0 0\n2 0 0\n0 3 0\n0 0 4\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  const ReadMeshResult read = read_mesh(path);
  MatrixX3d V(4, 3);
  V << 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0, 4;
  MatrixX3i F(4, 3);
  F << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2;
  EXPECT_EQ(read.mesh.V, V);
  EXPECT_EQ(read.mesh.F, F);
  EXPECT_EQ(validate_mesh(read.mesh.V, read.mesh.F).topology, Topology::kSphere);
}

TEST(ReadMesh, OffWithCgalStyleCommentsAndFaceColoursReads) {
  // CGAL's data puts '#' lines before the header and between sections, and colours after faces.
  TempDir dir;
  const std::string path = dir.file("commented.off");
  write_text(path,
             "# written by a CGAL demo\n# second comment line\n\nOFF\n# vertices faces edges\n4 4 0\n\n"
             "0 0 0\n1 0 0 # a trailing comment\n0 1 0\n0 0 1\n# faces follow\n"
             "3 0 2 1 0.5 0.5 0.5\n3 0 1 3\n3 1 2 3 1 0 0 1\n3 0 3 2\n");
  const ReadMeshResult read = read_mesh(path);
  ASSERT_EQ(read.mesh.V.rows(), 4);
  ASSERT_EQ(read.mesh.F.rows(), 4);
  EXPECT_EQ(read.mesh.V.row(1), Eigen::RowVector3d(1, 0, 0));
  EXPECT_EQ(read.mesh.F.row(2), Eigen::RowVector3i(1, 2, 3));
  EXPECT_EQ(validate_mesh(read.mesh.V, read.mesh.F).topology, Topology::kSphere);
}

TEST(ReadMesh, QuadsAndPolygonsAreFanTriangulatedWithANote) {
  TempDir dir;
  const std::string path = dir.file("polygons.off");
  // A quad and a pentagon sharing the edge 1-2, plus a triangle on the quad's top edge.
  write_text(path, "OFF\n8 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n3 0.5 0\n2 1 0\n0.5 2 0\n"
                   "4 0 1 2 3\n5 1 4 5 6 2\n3 3 2 7\n");
  const ReadMeshResult read = read_mesh(path);
  EXPECT_EQ(read.polygons_triangulated, 2u);
  ASSERT_EQ(read.mesh.F.rows(), 2 + 3 + 1);
  ASSERT_FALSE(read.notes.empty());
  EXPECT_NE(read.notes.front().find("2 polygons"), std::string::npos) << read.notes.front();
  EXPECT_NE(read.notes.front().find("triangles"), std::string::npos) << read.notes.front();
  // The triangles tile each polygon: together they are the flat disk the polygons make.
  const MeshReport report = validate_mesh(read.mesh.V, read.mesh.F);
  EXPECT_EQ(report.topology, Topology::kDisk);
  EXPECT_EQ(report.degenerate_faces, 0u);
  EXPECT_EQ(report.euler_characteristic, 1);
}

TEST(ReadMesh, ObjQuadIsTriangulatedWithANote) {
  TempDir dir;
  const std::string path = dir.file("quad.obj");
  write_text(path, "# a quad and a triangle\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3 4\nf 2 5 3\n");
  const ReadMeshResult read = read_mesh(path);
  EXPECT_EQ(read.polygons_triangulated, 1u);
  ASSERT_EQ(read.notes.size(), 1u);
  EXPECT_NE(read.notes.front().find("1 polygon "), std::string::npos) << read.notes.front();
  ASSERT_EQ(read.mesh.F.rows(), 3);
  EXPECT_EQ(validate_mesh(read.mesh.V, read.mesh.F).topology, Topology::kDisk);
}

TEST(ReadMesh, OutOfRangeIndexIsKeptForValidationToSee) {
  TempDir dir;
  const std::string path = dir.file("bad_index.off");
  write_text(path, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  const ReadMeshResult read = read_mesh(path);
  ASSERT_EQ(read.mesh.F.rows(), 1);
  EXPECT_EQ(read.mesh.F.row(0), Eigen::RowVector3i(0, 1, 7));
  EXPECT_EQ(validate_mesh(read.mesh.V, read.mesh.F).invalid_indices, 1u);
}

// Four vertices, the first with a non-finite x, and two faces.
struct NonFiniteFile {
  const char* name;
  const char* text;
};
std::ostream& operator<<(std::ostream& out, const NonFiniteFile& f) { return out << f.name; }

class ReadMeshNonFinite : public ::testing::TestWithParam<NonFiniteFile> {};

TEST_P(ReadMeshNonFinite, IsAnErrorOrKeptAsWritten) {
  // Either the reader refuses the file (naming it), or validation must be able to see the non-finite
  // coordinate and every other vertex and face must be as written; silently dropping the vertex or
  // zeroing the rest is wrong.
  TempDir dir;
  const std::string path = dir.file(GetParam().name);
  write_text(path, GetParam().text);
  try {
    const ReadMeshResult read = read_mesh(path);
    ASSERT_EQ(read.mesh.V.rows(), 4);
    ASSERT_EQ(read.mesh.F.rows(), 2);
    EXPECT_FALSE(std::isfinite(read.mesh.V(0, 0)));
    EXPECT_EQ(read.mesh.V.row(3), Eigen::RowVector3d(1, 1, 0));
    EXPECT_EQ(read.mesh.F.row(1), Eigen::RowVector3i(1, 3, 2));
    EXPECT_EQ(validate_mesh(read.mesh.V, read.mesh.F).non_finite_coordinates, 1u);
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, ReadMeshNonFinite,
    ::testing::Values(
        NonFiniteFile{"nan.off", "OFF\n4 2 0\nnan 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n"},
        NonFiniteFile{"inf.off", "OFF\n4 2 0\ninf 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n"},
        NonFiniteFile{"nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n"},
        NonFiniteFile{"inf.obj", "v inf 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n"},
        NonFiniteFile{"inf.ply",
                      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
                      "inf 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n"}),
    [](const auto& info) {
      std::string name = info.param.name;
      std::replace(name.begin(), name.end(), '.', '_');
      return name;
    });

TEST(ReadMesh, MissingFileIsAnIoErrorNamingIt) {
  TempDir dir;
  expect_io_error_naming(dir.file("does_not_exist.off"));
}

TEST(ReadMesh, FolderIsAnIoErrorNamingIt) {
  TempDir dir;
  std::filesystem::create_directory(dir.file("folder.off"));
  expect_io_error_naming(dir.file("folder.off"));
}

TEST(ReadMesh, EmptyFileIsAnIoErrorNamingIt) {
  TempDir dir;
  for (const char* ext : {"off", "obj", "ply", "stl"}) {
    const std::string path = dir.file(std::string("empty.") + ext);
    write_text(path, "");
    SCOPED_TRACE(path);
    expect_io_error_naming(path);
  }
}

TEST(ReadMesh, UnknownOrMissingExtensionIsAnIoErrorNamingIt) {
  TempDir dir;
  const std::string off_text = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  for (const char* name : {"mesh.xyz", "mesh.off.bak", "mesh"}) {
    const std::string path = dir.file(name);
    write_text(path, off_text);
    SCOPED_TRACE(path);
    expect_io_error_naming(path);
  }
}

TEST(ReadMesh, TextGarbageIsAnIoErrorNamingIt) {
  TempDir dir;
  for (const char* ext : {"off", "obj", "ply", "stl"}) {
    const std::string path = dir.file(std::string("garbage.") + ext);
    write_text(path, "this is not a mesh\nat all: 1 2 3\n");
    SCOPED_TRACE(path);
    expect_io_error_naming_bounded(path);
  }
}

TEST(ReadMesh, BinaryGarbageIsAnIoErrorNamingIt) {
  TempDir dir;
  std::mt19937 rng(7);
  std::string bytes;
  for (int i = 0; i < 4096; ++i) bytes.push_back(static_cast<char>(rng() & 0xff));
  for (const char* ext : {"off", "obj", "ply", "stl"}) {
    const std::string path = dir.file(std::string("noise.") + ext);
    write_text(path, bytes);
    SCOPED_TRACE(path);
    expect_io_error_naming_bounded(path);
  }
}

TEST(ReadMesh, RealOffCutInHalfIsAnIoErrorNamingIt) {
  // Cut inside the face list (cow.off keeps its vertices in the first third of the file).
  TempDir dir;
  const std::string text = test::read_text(test::real_mesh_path("cow"));
  const std::string path = dir.file("cow_half.off");
  write_text(path, text.substr(0, text.size() / 2));
  expect_io_error_naming(path);
}

TEST(ReadMesh, RealOffCutInItsVertexListIsAnIoErrorNamingIt) {
  TempDir dir;
  const std::string text = test::read_text(test::real_mesh_path("cow"));
  const std::string path = dir.file("cow_fifth.off");
  write_text(path, text.substr(0, text.size() / 5));
  expect_io_error_naming(path);
}

TEST(ReadMesh, RealOffMissingOnlyItsLastFaceIsAnIoErrorNamingIt) {
  TempDir dir;
  std::string text = test::read_text(test::real_mesh_path("cow"));
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  text.erase(text.rfind('\n') + 1);  // drop the last line
  const std::string path = dir.file("cow_but_one.off");
  write_text(path, text);
  expect_io_error_naming(path);
}

TEST(ReadMesh, OffCutInsideItsHeaderIsAnIoErrorNamingIt) {
  TempDir dir;
  const std::string path = dir.file("header_only.off");
  write_text(path, "OFF\n2904 58");
  expect_io_error_naming(path);
}

TEST(ReadMesh, PlyCutInHalfIsAnIoErrorNamingIt) {
  TempDir dir;
  const TriangleMesh sphere = test::icosphere(2);
  const std::string whole = dir.file("whole.ply");
  write_mesh(whole, sphere.V, sphere.F);
  const std::string text = test::read_text(whole);
  const std::string path = dir.file("half.ply");
  write_text(path, text.substr(0, text.size() / 2));
  expect_io_error_naming(path);
}

TEST(ReadMesh, RealMeshesReadWithTheirDeclaredCounts) {
  const ReadMeshResult cow = read_mesh(test::real_mesh_path("cow"));
  EXPECT_EQ(cow.mesh.V.rows(), 2904);
  EXPECT_EQ(cow.mesh.F.rows(), 5804);
  EXPECT_TRUE(cow.notes.empty());
  EXPECT_EQ(cow.polygons_triangulated, 0u);
  EXPECT_TRUE(cow.mesh.V.allFinite());
  EXPECT_GE(cow.mesh.F.minCoeff(), 0);
  EXPECT_LT(cow.mesh.F.maxCoeff(), 2904);
}

TEST(ReadMesh, RealQuadMeshIsTriangulatedWithANote) {
  // 3torus.off is 19 vertices and 23 quads.
  const ReadMeshResult torus = read_mesh(test::real_mesh_path("3torus"));
  EXPECT_EQ(torus.mesh.V.rows(), 19);
  EXPECT_EQ(torus.polygons_triangulated, 23u);
  EXPECT_EQ(torus.mesh.F.rows(), 46);
  ASSERT_FALSE(torus.notes.empty());
  EXPECT_NE(torus.notes.front().find("23 polygons"), std::string::npos) << torus.notes.front();
}


// A binary PLY of the tetrahedron above, with the given types and byte order, built byte by byte
// here (not by our writer) so that the reader is checked against the format, not against itself.
template <typename Coordinate, typename Count, typename Index>
std::string binary_ply(bool big_endian, const char* coordinate, const char* count, const char* index) {
  std::string out = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\ncomment skipped elements and properties around the ones read\nelement material 2\n"
                    "property uchar red\nproperty list uchar float weights\nelement vertex 4\nproperty " +
                    coordinate + " z\nproperty " + coordinate + " y\nproperty short flags\nproperty " + coordinate +
                    " x\nelement face 4\nproperty uchar tag\nproperty list " + count + " " + index +
                    " vertex_indices\nend_header\n";
  const auto put = [&](auto value) {
    char bytes[sizeof value];
    std::memcpy(bytes, &value, sizeof value);
    if (big_endian) std::reverse(bytes, bytes + sizeof value);
    out.append(bytes, sizeof value);
  };
  put(std::uint8_t{1});
  put(std::uint8_t{2});
  put(1.5f);
  put(2.5f);
  put(std::uint8_t{3});
  put(std::uint8_t{0});
  const int V[4][3] = {{0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {0, 0, 4}};
  for (const auto& v : V) {
    put(static_cast<Coordinate>(v[2]));
    put(static_cast<Coordinate>(v[1]));
    put(std::int16_t{-7});
    put(static_cast<Coordinate>(v[0]));
  }
  const int F[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  for (const auto& f : F) {
    put(std::uint8_t{9});
    put(static_cast<Count>(3));
    for (const int i : f) put(static_cast<Index>(i));
  }
  return out;
}

TEST(ReadMesh, BinaryPlyOfEveryByteOrderAndTypeReadsTheTetrahedron) {
  TempDir dir;
  MatrixX3d V(4, 3);
  V << 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0, 4;
  MatrixX3i F(4, 3);
  F << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2;
  const std::vector<std::pair<std::string, std::string>> files = {
      {"le_float_uchar_int.ply", binary_ply<float, std::uint8_t, std::int32_t>(false, "float", "uchar", "int")},
      {"be_float_uchar_int.ply", binary_ply<float, std::uint8_t, std::int32_t>(true, "float", "uchar", "int")},
      {"le_double_uint_ushort.ply", binary_ply<double, std::uint32_t, std::uint16_t>(false, "double", "uint", "ushort")},
      {"be_int8_short_uint8.ply", binary_ply<std::int8_t, std::int16_t, std::uint8_t>(true, "int8", "int16", "uint8")},
      {"be_uchar_char_uint.ply", binary_ply<std::uint8_t, std::int8_t, std::uint32_t>(true, "uchar", "char", "uint32")},
  };
  for (const auto& [name, bytes] : files) {
    SCOPED_TRACE(name);
    write_text(dir.file(name), bytes);
    const ReadMeshResult read = read_mesh(dir.file(name));
    EXPECT_EQ(read.mesh.V, V);
    EXPECT_EQ(read.mesh.F, F);
    // The same bytes from memory give the same mesh.
    const ReadMeshResult buffered = read_mesh_from_buffer(bytes, "ply");
    EXPECT_EQ(buffered.mesh.V, V);
    EXPECT_EQ(buffered.mesh.F, F);
  }
}

TEST(ReadMesh, AsciiPlyWithFacesFirstCrlfAndVertexIndexReads) {
  TempDir dir;
  const std::string path = dir.file("faces_first.ply");
  write_text(path, "ply\r\nformat ascii 1.0\r\nelement face 2\r\nproperty list uchar int vertex_index\r\n"
                   "element vertex 4\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\n"
                   "property uchar red\r\nend_header\r\n3 0 1 2\r\n4 0 2 3 1\r\n"
                   "0 0 0 1\r\n1 0 0 2\r\n0.1 1 0 3\r\n-1e-3 2 0 4\r\n");
  const ReadMeshResult read = read_mesh(path);
  ASSERT_EQ(read.mesh.V.rows(), 4);
  EXPECT_EQ(read.mesh.V(3, 0), -1e-3);  // ASCII PLY keeps full double precision
  EXPECT_EQ(read.mesh.V(2, 0), 0.1);
  EXPECT_EQ(read.mesh.F.rows(), 3);
  EXPECT_EQ(read.polygons_triangulated, 1u);
}

TEST(ReadMesh, StlCornersAtOnePositionAreOneVertexInOrderOfFirstAppearance) {
  // Two facets sharing the edge (1 0 0)-(0 1 0), the second writing -0 for 0; then a third
  // facet, all corners at one position (degenerate, kept for validation to report).
  const std::string text =
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 1 -0\nvertex 1 -0 0\nvertex 1 1 0\nendloop\nendfacet\n"
      "facet normal 0 0 0\nouter loop\nvertex 5 5 5\nvertex 5 5 5\nvertex 5 5 5\nendloop\nendfacet\nendsolid s\n";
  const ReadMeshResult read = read_mesh_from_buffer(text, "stl");
  MatrixX3d V(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 5, 5, 5;
  MatrixX3i F(3, 3);
  F << 0, 1, 2, 2, 1, 3, 4, 4, 4;
  EXPECT_EQ(read.mesh.V, V);
  EXPECT_EQ(read.mesh.F, F);
}

TEST(ReadMesh, BinaryStlWithAWrongCountSaysSo) {
  // Once "holds no vertices (is it a stl file?)".
  std::string bytes(84 + 50, '\0');
  bytes[80] = 2;  // two triangles declared, one present
  try {
    read_mesh_from_buffer(bytes, "stl");
    ADD_FAILURE() << "a wrong triangle count was accepted";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()),
              "the file is not a valid binary STL file: its header declares 2 triangles, which take 184 bytes, but the "
              "file has 134 bytes");
  }
}

TEST(ReadMesh, ObjNeverOpensItsMaterialLibrary) {
  // A material library that is a FIFO with no writer: opening it would block for ever.
  TempDir dir;
  const std::string fifo = dir.file("materials.mtl");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string path = dir.file("with_mtllib.obj");
  write_text(path, "mtllib " + fifo + "\nmtllib materials.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
  EXPECT_EXIT(
      {
        alarm(5);
        std::_Exit(read_mesh(path).mesh.F.rows() == 1 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(ReadMesh, EveryMessageIsOneLine) {
  // Control characters and line breaks from the file never reach a message.
  for (const auto& [bytes, format] : std::vector<std::pair<std::string, std::string>>{
           {"ply\nformat \x01\x02\r\rbinary 1.0\nend_header\n", "ply"},
           {"ply\nformat ascii 1.0\nfoo\r\rbar\nend_header\n", "ply"},
           {"solid x\nfacet normal 0 0 0 outer loop vertex 1 2 \x1b[31m\n", "stl"},
           {"v 0 0 0\nf 1 2 \x7f\x01\n", "obj"},
           {"\x01OFF\r\n", "off"}}) {
    try {
      read_mesh_from_buffer(bytes, format);
      ADD_FAILURE() << "accepted " << bytes;
    } catch (const IoError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.find_first_of("\n\r\x01\x02\x1b\x7f"), std::string::npos) << m;
    }
  }
}

}  // namespace
}  // namespace meshmorph
