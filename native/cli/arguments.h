#pragma once
// A small command-line parser: positional words, --flags and --options with one value.

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace meshmorph::cli {

// Wrong use of the command line; the message names the option and says what is wrong, and main
// prints it as one line with a pointer to --help.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Arguments {
  std::vector<std::string> positional;
  std::set<std::string> flags;
  std::map<std::string, std::string> options;

  bool has(const std::string& name) const { return flags.count(name) || options.count(name); }
  const std::string& value(const std::string& name) const;  // throws UsageError when missing
  // The option as an integer in min .. max; throws UsageError naming the option and the range.
  long integer(const std::string& name, long min, long max) const;
  // The option as a finite number (nan and inf refused); throws UsageError naming the option.
  double number(const std::string& name) const;
};

// @param[in] words   the words after the subcommand
// @param[in] flags   names (without --) that take no value
// @param[in] valued  names that take one value
Arguments parse_arguments(const std::vector<std::string>& words, const std::set<std::string>& flags,
                          const std::set<std::string>& valued);

// "3,17,42" -> {3, 17, 42}, each in 0 .. 2147483647; throws UsageError naming the option on anything else.
std::vector<int> parse_index_list(const std::string& text, const std::string& option);

// Refuses, before any work, an output path whose extension is not a mesh format (off, obj, ply, stl).
void require_mesh_extension(const std::string& path, const std::string& option);

}  // namespace meshmorph::cli
