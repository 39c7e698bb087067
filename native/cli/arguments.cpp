#include "arguments.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace meshmorph::cli {
namespace {

// A value quoted in a message: cut short, so that the message stays one short line.
std::string shown(const std::string& text) {
  std::string out = text.size() > 40 ? text.substr(0, 40) + "..." : text;
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  return "'" + out + "'";
}

// Whole-word integer; false on anything else or a value beyond long.
bool to_integer(const std::string& text, long& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtol(text.c_str(), &end, 10);
  return errno != ERANGE && end == text.c_str() + text.size();
}

}  // namespace

const std::string& Arguments::value(const std::string& name) const {
  const auto it = options.find(name);
  if (it == options.end()) throw UsageError("missing --" + name);
  return it->second;
}

long Arguments::integer(const std::string& name, long min, long max) const {
  const std::string& text = value(name);
  long v = 0;
  const std::string range = "from " + std::to_string(min) + " to " + std::to_string(max);
  if (!to_integer(text, v)) throw UsageError("--" + name + " expects an integer " + range + ", not " + shown(text));
  if (v < min || v > max) throw UsageError("--" + name + " must be " + range + ", not " + shown(text));
  return v;
}

double Arguments::number(const std::string& name) const {
  const std::string& text = value(name);
  char* end = nullptr;
  const double v = text.empty() ? 0 : std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size())
    throw UsageError("--" + name + " expects a number, not " + shown(text));
  if (!std::isfinite(v)) throw UsageError("--" + name + " must be a finite number, not " + shown(text));
  return v;
}

Arguments parse_arguments(const std::vector<std::string>& words, const std::set<std::string>& flags,
                          const std::set<std::string>& valued) {
  Arguments args;
  for (std::size_t k = 0; k < words.size(); ++k) {
    const std::string& word = words[k];
    if (word.size() > 2 && word.compare(0, 2, "--") == 0) {
      const std::string name = word.substr(2);
      if (flags.count(name)) {
        args.flags.insert(name);
      } else if (valued.count(name)) {
        if (k + 1 >= words.size()) throw UsageError("--" + name + " needs a value");
        args.options[name] = words[++k];
      } else {
        throw UsageError("unknown option " + shown(word));
      }
    } else {
      args.positional.push_back(word);
    }
  }
  return args;
}

std::vector<int> parse_index_list(const std::string& text, const std::string& option) {
  std::vector<int> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    long v = 0;
    if (!to_integer(item, v))
      throw UsageError("--" + option + " expects vertex indices like 3,17,42, not " + shown(item));
    if (v < 0 || v > 2147483647L)
      throw UsageError("--" + option + ": vertex index " + shown(item) + " is not in 0 to 2147483647");
    out.push_back(static_cast<int>(v));
  }
  return out;
}

void require_mesh_extension(const std::string& path, const std::string& option) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl")
    throw UsageError("--" + option + " must name a .off, .obj, .ply or .stl file, not " + shown(path));
}

}  // namespace meshmorph::cli
