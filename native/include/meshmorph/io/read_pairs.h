#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "meshmorph/warp/align_features.h"

namespace meshmorph {

// The most pairs a pairs file may hold: alignment time grows quickly with the count (2,000 pairs
// took 400 s), and an animator picks tens.
inline constexpr std::size_t kMaxFeaturePairs = 1000;

// Reads the pairs JSON of DESIGN.md: {"pairs": [{"source": 12, "target": 340, "name": "nose"}, ...]}.
// Indices are read as 64-bit integers and must lie in 0 .. 2147483647; "name" is optional but must
// be a string when given; at most kMaxFeaturePairs pairs.
// @throws IoError (missing, a folder, unreadable, not JSON) and InvalidPairsError (wrong fields,
//         naming the pair), each one line naming the file
std::vector<FeaturePair> read_pairs(const std::string& path);

// The same for a pairs file's text held in memory; messages name `name` in place of a path.
std::vector<FeaturePair> parse_pairs(std::string_view text, const std::string& name);

}  // namespace meshmorph
