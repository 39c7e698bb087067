#include "meshmorph/morph/check_pairs.h"

#include <algorithm>
#include <map>

#include "detail/boundary.h"
#include "meshmorph/error.h"

namespace meshmorph {

std::string pair_label(const std::vector<FeaturePair>& pairs, std::size_t k) {
  return k < pairs.size() && !pairs[k].name.empty() ? "'" + pairs[k].name + "'" : "pair " + std::to_string(k + 1);
}

void check_pairs(const std::vector<FeaturePair>& pairs, const FacesRef& Fs, Eigen::Index ns, const FacesRef& Ft,
                 Eigen::Index nt, bool disk) {
  MESHMORPH_REQUIRE(!pairs.empty(), InvalidPairsError, "no feature pairs given: pick at least one pair of vertices");
  const std::vector<char> source_rim = disk ? detail::boundary_vertices(Fs, ns) : std::vector<char>();
  const std::vector<char> target_rim = disk ? detail::boundary_vertices(Ft, nt) : std::vector<char>();
  std::map<int, std::size_t> seen_source, seen_target;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const FeaturePair& p = pairs[k];
    const std::string who = pair_label(pairs, k);
    MESHMORPH_REQUIRE(p.source >= 0 && p.source < ns, InvalidPairsError, who, ": source vertex ", p.source,
                      " does not exist (the source has ", ns, " vertices)");
    MESHMORPH_REQUIRE(p.target >= 0 && p.target < nt, InvalidPairsError, who, ": target vertex ", p.target,
                      " does not exist (the target has ", nt, " vertices)");
    const auto s = seen_source.emplace(p.source, k), t = seen_target.emplace(p.target, k);
    MESHMORPH_REQUIRE(s.second, InvalidPairsError, pair_label(pairs, s.first->second), " and ", who,
                      " use the same source vertex ", p.source);
    MESHMORPH_REQUIRE(t.second, InvalidPairsError, pair_label(pairs, t.first->second), " and ", who,
                      " use the same target vertex ", p.target);
    if (disk) {
      const bool s_rim = source_rim[static_cast<std::size_t>(p.source)], t_rim = target_rim[static_cast<std::size_t>(p.target)];
      MESHMORPH_REQUIRE(s_rim == t_rim, InvalidPairsError, who, ": source vertex ", p.source, " is ",
                        s_rim ? "on the boundary" : "inside", " but target vertex ", p.target, " is ",
                        t_rim ? "on the boundary" : "inside",
                        "; on disk-like meshes boundary features pair with boundary features");
    }
  }
}

}  // namespace meshmorph
