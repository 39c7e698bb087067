// Tests of meshmorph/io/write_mesh.h: the files hold the given vertices in order and the given faces,
// checked with small parsers of the tests' own (not with read_mesh), and bad requests are errors that
// name the file.

#include "meshmorph/io/write_mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "meshmorph/error.h"
#include "meshmorph/io/read_mesh.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

using test::TempDir;

// A plain OFF file as the test reads it: header, counts, "x y z" lines, "3 a b c" lines.
TriangleMesh parse_off(const std::string& text) {
  std::istringstream in(text);
  std::string keyword;
  long nv = 0, nf = 0, ne = 0;
  in >> keyword >> nv >> nf >> ne;
  EXPECT_EQ(keyword, "OFF");
  TriangleMesh mesh;
  mesh.V.resize(nv, 3);
  mesh.F.resize(nf, 3);
  for (long i = 0; i < nv; ++i) in >> mesh.V(i, 0) >> mesh.V(i, 1) >> mesh.V(i, 2);
  for (long f = 0; f < nf; ++f) {
    int corners = 0;
    in >> corners >> mesh.F(f, 0) >> mesh.F(f, 1) >> mesh.F(f, 2);
    EXPECT_EQ(corners, 3);
  }
  EXPECT_FALSE(in.fail()) << "the OFF file is shorter than its header says";
  return mesh;
}

// "v x y z" and "f a b c" (1-based, optionally a/b/c) lines of an OBJ file.
TriangleMesh parse_obj(const std::string& text) {
  std::istringstream in(text);
  std::vector<Eigen::RowVector3d> points;
  std::vector<Eigen::RowVector3i> faces;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string tag;
    words >> tag;
    if (tag == "v") {
      Eigen::RowVector3d p;
      words >> p(0) >> p(1) >> p(2);
      points.push_back(p);
    } else if (tag == "f") {
      Eigen::RowVector3i t;
      for (int k = 0; k < 3; ++k) {
        std::string corner;
        words >> corner;
        t(k) = std::stoi(corner.substr(0, corner.find('/'))) - 1;
      }
      faces.push_back(t);
    }
  }
  TriangleMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) mesh.V.row(static_cast<Eigen::Index>(i)) = points[i];
  mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) mesh.F.row(static_cast<Eigen::Index>(f)) = faces[f];
  return mesh;
}

// An icosphere with one isolated vertex appended: the writer must keep it (vertex order is the
// contract with the pairs file and with Blender's vertex indices).
TriangleMesh sphere_with_isolated_vertex() {
  const TriangleMesh sphere = test::icosphere(1);
  TriangleMesh mesh;
  mesh.V.resize(sphere.V.rows() + 1, 3);
  mesh.V << sphere.V, Eigen::RowVector3d(2.0, 0.5, -0.25);
  mesh.F = sphere.F;
  return mesh;
}

template <typename ErrorType>
void expect_error_naming(const std::string& path, const TriangleMesh& mesh) {
  try {
    write_mesh(path, mesh.V, mesh.F);
    ADD_FAILURE() << "write_mesh(" << path << ") did not throw";
  } catch (const ErrorType& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << "message does not name the file: " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "write_mesh(" << path << ") threw " << typeid(e).name() << ": " << e.what();
  }
}

TEST(WriteMesh, OffHoldsTheVerticesInOrderAndTheFacesAsGiven) {
  TempDir dir;
  const TriangleMesh mesh = sphere_with_isolated_vertex();
  const std::string path = dir.file("mesh.off");
  write_mesh(path, mesh.V, mesh.F);
  const TriangleMesh written = parse_off(test::read_text(path));
  ASSERT_EQ(written.V.rows(), mesh.V.rows());
  EXPECT_EQ(written.F, mesh.F);
  EXPECT_LE((written.V - mesh.V).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(WriteMesh, ObjHoldsTheVerticesInOrderAndTheFacesAsGiven) {
  TempDir dir;
  const TriangleMesh mesh = sphere_with_isolated_vertex();
  const std::string path = dir.file("mesh.obj");
  write_mesh(path, mesh.V, mesh.F);
  const TriangleMesh written = parse_obj(test::read_text(path));
  ASSERT_EQ(written.V.rows(), mesh.V.rows());
  EXPECT_EQ(written.F, mesh.F);
  EXPECT_LE((written.V - mesh.V).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(WriteMesh, PlyKeepsTheIsolatedVertexAndTheFaces) {
  TempDir dir;
  const TriangleMesh mesh = sphere_with_isolated_vertex();
  const std::string path = dir.file("mesh.ply");
  write_mesh(path, mesh.V, mesh.F);
  const ReadMeshResult read = read_mesh(path);
  ASSERT_EQ(read.mesh.V.rows(), mesh.V.rows());
  EXPECT_EQ(read.mesh.F, mesh.F);
  EXPECT_LE((read.mesh.V - mesh.V).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(WriteMesh, TextFormatsKeepDoublesExactly) {
  // write_mesh.cpp writes 17 significant digits so that "parameterizations written as text read back
  // to the same doubles"; the icosphere's coordinates are not floats, so this needs double precision
  // on the whole path.
  TempDir dir;
  const TriangleMesh sphere = test::icosphere(1);
  for (const char* ext : {"off", "obj", "ply"}) {
    SCOPED_TRACE(ext);
    const std::string path = dir.file(std::string("sphere.") + ext);
    write_mesh(path, sphere.V, sphere.F);
    const ReadMeshResult read = read_mesh(path);
    ASSERT_EQ(read.mesh.V.rows(), sphere.V.rows());
    EXPECT_EQ((read.mesh.V - sphere.V).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(WriteMesh, StlFacetNormalsAreTheUnitFaceNormals) {
  TempDir dir;
  const TriangleMesh sphere = test::icosphere(1);
  const std::string path = dir.file("sphere.stl");
  write_mesh(path, sphere.V, sphere.F);
  std::istringstream in(test::read_text(path));
  std::string word;
  int facets = 0;
  while (in >> word) {
    if (word != "normal") continue;
    Eigen::Vector3d n;
    Eigen::Vector3d corner[3];
    std::string skip;
    in >> n(0) >> n(1) >> n(2) >> skip >> skip;  // "outer loop"
    for (auto& c : corner) in >> skip >> c(0) >> c(1) >> c(2);  // "vertex x y z"
    const Eigen::Vector3d expected = (corner[1] - corner[0]).cross(corner[2] - corner[0]).normalized();
    EXPECT_NEAR((n - expected).norm(), 0.0, 1e-5) << "facet " << facets << ": normal " << n.transpose();
    ++facets;
  }
  EXPECT_EQ(facets, sphere.F.rows());
}

TEST(WriteMesh, UnknownExtensionIsAnIoErrorNamingTheFileAndWritesNothing) {
  TempDir dir;
  const TriangleMesh sphere = test::icosphere(0);
  for (const char* name : {"mesh.xyz", "mesh"}) {
    const std::string path = dir.file(name);
    SCOPED_TRACE(path);
    expect_error_naming<IoError>(path, sphere);
    EXPECT_FALSE(std::filesystem::exists(path));
  }
}

TEST(WriteMesh, UppercaseExtensionIsAcceptedAsReadMeshAcceptsIt) {
  TempDir dir;
  const TriangleMesh sphere = test::icosphere(0);
  const std::string path = dir.file("MESH.OFF");
  ASSERT_NO_THROW(write_mesh(path, sphere.V, sphere.F));
  EXPECT_EQ(read_mesh(path).mesh.F, sphere.F);
}

TEST(WriteMesh, MissingFolderIsAnIoErrorNamingTheFile) {
  TempDir dir;
  expect_error_naming<IoError>(dir.file("no/such/folder/mesh.off"), test::icosphere(0));
}

TEST(WriteMesh, FaceIndexOutOfRangeIsAnErrorNamingTheFile) {
  TempDir dir;
  TriangleMesh sphere = test::icosphere(0);
  sphere.F(3, 1) = 12;  // one past the last vertex
  expect_error_naming<InvalidMeshError>(dir.file("bad.off"), sphere);
  sphere.F(3, 1) = -1;
  expect_error_naming<InvalidMeshError>(dir.file("bad.obj"), sphere);
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.off")));
}

TEST(WriteMesh, BrokenConnectivityIsWrittenAsGivenOrRefusedWithAnError) {
  // A flipped face or a non-manifold edge does not fit a halfedge mesh; the writer may refuse it, but
  // only with a library error naming the file, never by dropping faces silently or crashing.
  TempDir dir;
  const std::pair<std::string, TriangleMesh> cases[] = {{"flipped.off", test::flipped_face(1)},
                                                         {"fin.off", test::non_manifold_edge(1)}};
  for (const auto& [name, mesh] : cases) {
    SCOPED_TRACE(name);
    const std::string path = dir.file(name);
    try {
      write_mesh(path, mesh.V, mesh.F);
      const TriangleMesh written = parse_off(test::read_text(path));
      EXPECT_EQ(test::canonical_faces(written.F), test::canonical_faces(mesh.F));
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace meshmorph
