#include "arguments.h"

#include <sstream>

namespace meshmorph::cli {
namespace {

long to_integer(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw UsageError(what + " expects an integer, not '" + text + "'");
  return value;
}

}  // namespace

const std::string& Arguments::value(const std::string& name) const {
  const auto it = options.find(name);
  if (it == options.end()) throw UsageError("missing --" + name);
  return it->second;
}

long Arguments::integer(const std::string& name) const { return to_integer(value(name), "--" + name); }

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
        throw UsageError("unknown option " + word);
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
    const long v = to_integer(item, "--" + option);
    if (v < 0 || v > 2147483647L) throw UsageError("--" + option + ": vertex index " + item + " is out of range");
    out.push_back(static_cast<int>(v));
  }
  return out;
}

}  // namespace meshmorph::cli
