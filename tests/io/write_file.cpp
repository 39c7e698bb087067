// Tests of meshmorph/io/write_file.h: all or nothing. A complete write replaces the file and leaves
// no temporary behind; a failed one (no folder, a folder in the way, a full disk, a name too long)
// is an IoError naming the path and leaves the old contents and no temporary file.

#include "meshmorph/io/write_file.h"

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>

#include "meshmorph/error.h"
#include "meshmorph/io/write_mesh.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

using test::read_text;
using test::TempDir;
using test::write_text;

std::size_t entries(const std::filesystem::path& folder) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(folder)) ++n;
  return n;
}

void expect_io_error_naming(const std::string& path, const std::string& contents) {
  try {
    write_file(path, contents);
    ADD_FAILURE() << "write_file(" << path << ") did not throw";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

TEST(WriteFile, ReplacesTheFileAndLeavesNoTemporary) {
  TempDir dir;
  const std::string path = dir.file("report.json");
  write_text(path, "old");
  write_file(path, "new contents\n");
  EXPECT_EQ(read_text(path), "new contents\n");
  EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(WriteFile, MissingFolderIsAnIoErrorAndCreatesNothing) {
  TempDir dir;
  expect_io_error_naming(dir.file("absent/report.json"), "x");
  EXPECT_EQ(entries(dir.path()), 0u);
}

TEST(WriteFile, FolderInTheWayIsAnIoErrorAndStaysAFolder) {
  TempDir dir;
  std::filesystem::create_directory(dir.file("out.obj"));
  expect_io_error_naming(dir.file("out.obj"), "x");
  EXPECT_TRUE(std::filesystem::is_directory(dir.file("out.obj")));
  EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(WriteFile, NameTooLongIsAnIoErrorNamingIt) {
  // 300 characters: more than a file name may have (255); the CLI once said "internal error" here.
  TempDir dir;
  expect_io_error_naming(dir.file(std::string(300, 'a') + ".obj"), "x");
  EXPECT_EQ(entries(dir.path()), 0u);
}

[[noreturn]] void write_on_a_full_disk(const std::string& path) {
  // A file size limit makes the disk "full" after 64 KiB; writes past it fail with EFBIG.
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit limit;
  limit.rlim_cur = limit.rlim_max = 64 << 10;
  setrlimit(RLIMIT_FSIZE, &limit);
  int status = 1;
  try {
    write_file(path, std::string(1 << 20, 'x'));
    std::fprintf(stderr, "the write did not fail\n");
  } catch (const IoError& e) {
    status = std::string(e.what()).find(path) != std::string::npos ? 0 : 2;
    std::fprintf(stderr, "%s\n", e.what());
  }
  std::fflush(stderr);
  std::_Exit(status);
}

TEST(WriteFile, FullDiskIsAnIoErrorAndKeepsTheOldFile) {
  TempDir dir;
  const std::string path = dir.file("frame_0000.obj");
  write_text(path, "the previous frame\n");
  EXPECT_EXIT(write_on_a_full_disk(path), ::testing::ExitedWithCode(0), "cannot write the file");
  EXPECT_EQ(read_text(path), "the previous frame\n");
  EXPECT_EQ(entries(dir.path()), 1u) << "the temporary file was left behind";
}

TEST(WriteFile, WriteMeshOnAFullDiskLeavesNoHalfMesh) {
  TempDir dir;
  const std::string path = dir.file("sphere.obj");
  const TriangleMesh sphere = test::icosphere(4);  // well over 64 KiB as OBJ text
  EXPECT_EXIT(
      {
        std::signal(SIGXFSZ, SIG_IGN);
        rlimit limit;
        limit.rlim_cur = limit.rlim_max = 64 << 10;
        setrlimit(RLIMIT_FSIZE, &limit);
        try {
          write_mesh(path, sphere.V, sphere.F);
        } catch (const IoError&) {
          std::_Exit(0);
        }
        std::_Exit(1);
      },
      ::testing::ExitedWithCode(0), "");
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(entries(dir.path()), 0u);
}

}  // namespace
}  // namespace meshmorph
