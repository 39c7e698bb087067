#pragma once
// Whitespace-separated words of a text held in memory, for the PLY and STL readers. Views into the
// text, no copies; each call moves forward, so a pass over a file is linear in its size.

#include <cstdint>
#include <string_view>

namespace meshmorph::detail {

class Tokens {
 public:
  explicit Tokens(std::string_view text, std::size_t start = 0) : text_(text), pos_(start) {}

  // The next word, or an empty view at the end of the text.
  std::string_view next();
  // Skips what is left of the current line (an STL solid's name).
  void skip_line();
  std::size_t remaining() const { return text_.size() - pos_; }

 private:
  std::string_view text_;
  std::size_t pos_;
};

// Whole-word parses: false when the word has anything else in it or the value does not fit.
bool parse_double(std::string_view word, double& value);  // nan and inf are accepted
bool parse_int64(std::string_view word, std::int64_t& value);
// ASCII case-insensitive equality, for STL keywords.
bool same_word(std::string_view a, std::string_view b);

}  // namespace meshmorph::detail
