// Tests of meshmorph/io/read_pairs.h: the pairs file as written, and every wrong one an error line
// naming the file (and the pair). Files that once misbehaved are in tests/data/regressions/.

#include "meshmorph/io/read_pairs.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "meshmorph/error.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

using test::TempDir;
using test::write_text;

template <typename Error>
std::string message_of(const std::string& text) {
  try {
    parse_pairs(text, "p.json");
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for " << text;
  return "";
}

TEST(ReadPairs, ReadsIndicesAndNames) {
  TempDir dir;
  const std::string path = dir.file("pairs.json");
  write_text(path,
             R"({"pairs": [{"source": 12, "target": 340, "name": "nose"}, {"source": 2147483647, "target": 0}]})");
  const std::vector<FeaturePair> pairs = read_pairs(path);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].source, 12);
  EXPECT_EQ(pairs[0].target, 340);
  EXPECT_EQ(pairs[0].name, "nose");
  EXPECT_EQ(pairs[1].source, 2147483647);
  EXPECT_EQ(pairs[1].name, "");
}

TEST(ReadPairs, IndicesDoNotWrap) {
  // 2^32 once became vertex 0 (and 2^40 too): indices are read as 64-bit and refused above INT_MAX.
  for (const char* big : {"4294967296", "1099511627776", "2147483648", "9223372036854775807", "18446744073709551615"}) {
    const std::string m =
        message_of<InvalidPairsError>(std::string(R"({"pairs": [{"source": 1, "target": )") + big + "}]}");
    EXPECT_NE(m.find(std::string("index ") + big + " is above"), std::string::npos) << m;
    EXPECT_NE(m.find("p.json: pair 0"), std::string::npos) << m;
  }
  EXPECT_NE(message_of<InvalidPairsError>(R"({"pairs": [{"source": -3, "target": 1, "name": "ear"}]})")
                .find(R"(pair 0 ("ear"): "source" index -3 is negative)"),
            std::string::npos);
}

TEST(ReadPairs, NameThatIsNotAStringIsAnError) {
  for (const char* name : {"7", "null", "[\"a\"]", "{}", "true"}) {
    const std::string m =
        message_of<InvalidPairsError>(std::string(R"({"pairs": [{"source": 1, "target": 2, "name": )") + name + "}]}");
    EXPECT_NE(m.find(R"(pair 0: "name" must be a string)"), std::string::npos) << m;
  }
}

TEST(ReadPairs, AtMostAThousandPairs) {
  std::string text = R"({"pairs": [)";
  for (int k = 0; k <= 1000; ++k) text += (k ? "," : "") + std::string(R"({"source": 1, "target": 2})");
  const std::string m = message_of<InvalidPairsError>(text + "]}");
  EXPECT_NE(m.find("holds 1001 pairs; meshmorph takes at most 1000"), std::string::npos) << m;
}

TEST(ReadPairs, NotJsonIsOneIoErrorLine) {
  const std::string m = message_of<IoError>("{\"pairs\": [\n\n{\"source\": 1,\n");
  EXPECT_NE(m.find("p.json: not a JSON file"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

TEST(ReadPairs, AFolderIsAnIoErrorNamingIt) {
  // Once "internal error: basic_filebuf::underflow".
  TempDir dir;
  std::filesystem::create_directory(dir.file("pairs.json"));
  try {
    read_pairs(dir.file("pairs.json"));
    ADD_FAILURE() << "a folder was read as pairs";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("pairs.json") + ": is a folder, not a pairs file");
  }
}

TEST(ReadPairs, MissingFileIsAnIoErrorNamingIt) {
  TempDir dir;
  EXPECT_THROW(
      {
        try {
          read_pairs(dir.file("absent.json"));
        } catch (const IoError& e) {
          EXPECT_NE(std::string(e.what()).find(dir.file("absent.json")), std::string::npos);
          throw;
        }
      },
      IoError);
}

}  // namespace
}  // namespace meshmorph
