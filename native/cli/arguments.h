#pragma once
// A small command-line parser: positional words, --flags and --options with one value.

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace meshmorph::cli {

// Wrong use of the command line; the message says what is wrong and main prints the usage.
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
  long integer(const std::string& name) const;              // throws UsageError when not an integer
};

// @param[in] words   the words after the subcommand
// @param[in] flags   names (without --) that take no value
// @param[in] valued  names that take one value
Arguments parse_arguments(const std::vector<std::string>& words, const std::set<std::string>& flags,
                          const std::set<std::string>& valued);

// "3,17,42" -> {3, 17, 42}; throws UsageError naming the option on anything else.
std::vector<int> parse_index_list(const std::string& text, const std::string& option);

}  // namespace meshmorph::cli
