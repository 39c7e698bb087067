#include "meshmorph/io/read_pairs.h"

#include <climits>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "meshmorph/error.h"

namespace meshmorph {
namespace {

// A pairs file of kMaxFeaturePairs named pairs is far below this; anything larger is not one.
constexpr std::uintmax_t kMaxPairsFileBytes = 16u << 20;

std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

// "pair 3" or "pair 3 ("nose")", the name as JSON (escaped, so the message stays one line), cut short.
std::string pair_label(std::size_t k, const nlohmann::json& p) {
  std::string label = "pair " + std::to_string(k);
  if (p.is_object() && p.contains("name") && p["name"].is_string()) {
    std::string name = nlohmann::json(p["name"]).dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
    if (name.size() > 42) name = name.substr(0, 40) + "...\"";
    label += " (" + name + ")";
  }
  return label;
}

int vertex_index(const nlohmann::json& p, const char* side, std::size_t k, const std::string& name) {
  const auto fail = [&](const std::string& why) {
    throw InvalidPairsError(name + ": " + pair_label(k, p) + ": " + why);
  };
  if (!p.contains(side)) fail(std::string("has no \"") + side + "\" vertex index");
  const nlohmann::json& v = p[side];
  if (!v.is_number_integer()) fail(std::string("\"") + side + "\" must be an integer vertex index");
  // 64-bit first: a cast to int would wrap 2^40 to vertex 0.
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(INT_MAX))
      fail(std::string("\"") + side + "\" index " + std::to_string(u) +
           " is above the largest vertex index, 2147483647");
    return static_cast<int>(u);
  }
  const auto i = v.get<std::int64_t>();
  if (i < 0) fail(std::string("\"") + side + "\" index " + std::to_string(i) + " is negative");
  if (i > INT_MAX)
    fail(std::string("\"") + side + "\" index " + std::to_string(i) + " is above the largest vertex index, 2147483647");
  return static_cast<int>(i);
}

}  // namespace

std::vector<FeaturePair> parse_pairs(std::string_view text, const std::string& name) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::exception& e) {
    throw IoError(one_line(name + ": not a JSON file (" + e.what() + ")"));
  }
  MESHMORPH_REQUIRE(j.is_object() && j.contains("pairs") && j["pairs"].is_array(), InvalidPairsError, name,
                    ": expected {\"pairs\": [{\"source\": i, \"target\": j, \"name\": \"...\"}, ...]}");
  const nlohmann::json& list = j["pairs"];
  MESHMORPH_REQUIRE(list.size() <= kMaxFeaturePairs, InvalidPairsError, name, ": holds ", list.size(),
                    " pairs; meshmorph takes at most ", kMaxFeaturePairs);
  std::vector<FeaturePair> pairs;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const nlohmann::json& p = list[k];
    MESHMORPH_REQUIRE(p.is_object(), InvalidPairsError, name, ": pair ", k,
                      " must be an object {\"source\": i, \"target\": j, \"name\": \"...\"}");
    const int source = vertex_index(p, "source", k, name);
    const int target = vertex_index(p, "target", k, name);
    MESHMORPH_REQUIRE(!p.contains("name") || p["name"].is_string(), InvalidPairsError, name, ": pair ", k,
                      ": \"name\" must be a string");
    pairs.push_back({source, target, p.contains("name") ? p["name"].get<std::string>() : std::string()});
  }
  return pairs;
}

std::vector<FeaturePair> read_pairs(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  MESHMORPH_REQUIRE(fs::exists(path, ec), IoError, path, ": cannot open the pairs file (no such file)");
  MESHMORPH_REQUIRE(!fs::is_directory(path, ec), IoError, path, ": is a folder, not a pairs file");
  MESHMORPH_REQUIRE(fs::is_regular_file(path, ec), IoError, path, ": is not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  MESHMORPH_REQUIRE(!ec, IoError, path, ": cannot read the pairs file (", ec.message(), ")");
  MESHMORPH_REQUIRE(size <= kMaxPairsFileBytes, IoError, path, ": is ", size,
                    " bytes, too large for a pairs file (at most 16 MiB)");
  std::ifstream in(path, std::ios::binary);
  MESHMORPH_REQUIRE(in.good(), IoError, path, ": cannot open the pairs file");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  MESHMORPH_REQUIRE(in.gcount() == static_cast<std::streamsize>(size), IoError, path, ": cannot read the pairs file");
  return parse_pairs(text, path);
}

}  // namespace meshmorph
