#include "meshmorph/morph/check_landmark_order.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Geometry>

#include "meshmorph/error.h"
#include "meshmorph/morph/check_pairs.h"

namespace meshmorph {
namespace {

// The area-weighted centroid of the surface: the point the landmarks are seen from.
Eigen::Vector3d surface_centroid(const VerticesRef& V, const FacesRef& F) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double area = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const double w = (b - a).cross(c - a).norm();
    sum += w * (a + b + c) / 3;
    area += w;
  }
  return area > 0 ? Eigen::Vector3d(sum / area) : Eigen::Vector3d(V.colwise().mean().transpose());
}

// +1 or -1 for the turn a -> b -> c seen from outside (from the centroid o looking out), 0 unless the
// three directions from o are clearly not in one plane: |det| / (|a||b||c|) at least min_volume.
int clear_turn(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double min_volume) {
  const double det = a.dot(b.cross(c)), scale = a.norm() * b.norm() * c.norm();
  if (scale == 0 || std::abs(det) < min_volume * scale) return 0;
  return det > 0 ? 1 : -1;
}

// The surface's area vector (sum of face normals by area): for a disk-like surface, the side it faces.
Eigen::Vector3d area_vector(const VerticesRef& V, const FacesRef& F) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    sum += (b - a).cross(c - a);
  }
  return sum.normalized();
}

// On a disk-like surface, +1 or -1 for the turn a -> b -> c about the area vector N, 0 unless the
// triangle is clearly not flat seen along N: twice its area at least min_volume * longest edge^2.
int clear_flat_turn(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                    const Eigen::Vector3d& N, double min_volume) {
  const auto flat = [&](const Eigen::Vector3d& x) { return Eigen::Vector3d(x - x.dot(N) * N); };
  const Eigen::Vector3d pa = flat(a), pb = flat(b), pc = flat(c);
  const double twice_area = (pb - pa).cross(pc - pa).dot(N);
  const double longest = std::max({(pb - pa).squaredNorm(), (pc - pb).squaredNorm(), (pa - pc).squaredNorm()});
  if (longest == 0 || std::abs(twice_area) < min_volume * longest) return 0;
  return twice_area > 0 ? 1 : -1;
}

// Each pair's landmark on one surface, relative to that surface's centroid; the turn of a triple of
// them follows the winding of the faces when the surface is star-shaped around it, and flips only
// when the triple passes through a plane with the centroid.
std::vector<Eigen::Vector3d> seen_from_centroid(const std::vector<FeaturePair>& pairs, bool target,
                                                const VerticesRef& V, const FacesRef& F) {
  const Eigen::Vector3d o = surface_centroid(V, F);
  // The sign of the enclosed volume says whether the faces wind outward; inward winding turns every
  // triple, as it turns the maps.
  double volume = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    volume += (a - o).dot((b - o).cross(c - o));
  }
  std::vector<Eigen::Vector3d> out;
  for (const FeaturePair& p : pairs) {
    const Eigen::Vector3d x = V.row(target ? p.target : p.source).transpose() - o;
    out.push_back(volume < 0 ? Eigen::Vector3d(-x) : x);
  }
  return out;
}

// The exchanges of two pairs' targets that explain the reversed triples, greedily: each one taken while
// it leaves at most half of the triples reversed before it, among the pairs of pairs whose common
// triples are nearly all reversed. `turn(x, i, j, k, on_target)` is the triple's turn on one surface's
// landmark positions x (0 when unclear). Returns the exchanged pairs, two by two.
template <class Turn>
std::vector<int> explaining_swaps(const std::vector<Eigen::Vector3d>& source, std::vector<Eigen::Vector3d> target,
                                  const Turn& turn, std::size_t reversed_now) {
  const std::size_t n = source.size();
  struct Triple {
    std::size_t i, j, k;
    int source_turn;
  };
  std::vector<Triple> triples;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k)
        if (const int os = turn(source, i, j, k, false)) triples.push_back({i, j, k, os});
  const auto flipped = [&](const std::vector<Eigen::Vector3d>& x, const Triple& q) {
    const int ot = turn(x, q.i, q.j, q.k, true);
    return ot != 0 && ot != q.source_turn;
  };
  std::vector<int> swaps;
  std::vector<char> used(n, 0);
  while (reversed_now > 0) {
    std::vector<char> flipped_now(triples.size());
    for (std::size_t q = 0; q < triples.size(); ++q) flipped_now[q] = flipped(target, triples[q]);
    // Exchanging two targets turns over every triple with both in it, so a swapped pair has nearly all
    // of those reversed (3 in 4 of at least two judged); only such pairs are tried.
    std::vector<std::size_t> judged_with(n * n, 0), reversed_with(n * n, 0);
    for (std::size_t q = 0; q < triples.size(); ++q) {
      const Triple& t = triples[q];
      if (turn(target, t.i, t.j, t.k, true) == 0) continue;
      for (const std::size_t e : {t.i * n + t.j, t.i * n + t.k, t.j * n + t.k}) {
        ++judged_with[e];
        reversed_with[e] += flipped_now[q];
      }
    }
    const auto nearly_all_reversed = [&](std::size_t a, std::size_t b) {
      const std::size_t e = a * n + b;
      return judged_with[e] >= 2 && 4 * reversed_with[e] >= 3 * judged_with[e];
    };
    std::size_t best = reversed_now, best_a = 0, best_b = 0;
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) {
        if (used[a] || used[b] || !nearly_all_reversed(a, b)) continue;
        std::swap(target[a], target[b]);
        std::size_t after = reversed_now;
        for (std::size_t q = 0; q < triples.size(); ++q) {
          const Triple& t = triples[q];
          if (t.i != a && t.j != a && t.k != a && t.i != b && t.j != b && t.k != b) continue;
          after = after - static_cast<std::size_t>(flipped_now[q]) + static_cast<std::size_t>(flipped(target, t));
        }
        std::swap(target[a], target[b]);
        if (after < best) {
          best = after;
          best_a = a;
          best_b = b;
        }
      }
    if (2 * best > reversed_now) break;
    std::swap(target[best_a], target[best_b]);
    used[best_a] = used[best_b] = 1;
    swaps.push_back(static_cast<int>(best_a));
    swaps.push_back(static_cast<int>(best_b));
    reversed_now = best;
  }
  return swaps;
}

}  // namespace

LandmarkOrderReport compare_landmark_order(const std::vector<FeaturePair>& pairs, const VerticesRef& Vs,
                                           const FacesRef& Fs, const VerticesRef& Vt, const FacesRef& Ft,
                                           WarpDomain domain, const LandmarkOrderOptions& options) {
  LandmarkOrderReport report;
  const std::size_t n = pairs.size();
  if (n < 4) return report;  // three points can be carried onto three in either order by a smooth map
  const std::vector<Eigen::Vector3d> s = seen_from_centroid(pairs, false, Vs, Fs);
  const std::vector<Eigen::Vector3d> t = seen_from_centroid(pairs, true, Vt, Ft);
  const bool disk = domain == WarpDomain::kDisk;
  const Eigen::Vector3d Ns = disk ? area_vector(Vs, Fs) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d Nt = disk ? area_vector(Vt, Ft) : Eigen::Vector3d::Zero();
  const auto turn = [&](const std::vector<Eigen::Vector3d>& x, const Eigen::Vector3d& N, std::size_t i, std::size_t j,
                        std::size_t k) {
    return disk ? clear_flat_turn(x[i], x[j], x[k], N, options.min_volume) : clear_turn(x[i], x[j], x[k], options.min_volume);
  };
  std::vector<std::size_t> judged(n, 0), reversed(n, 0);
  // Per pair of pairs (i * n + j, i < j): the triples with both, judged and reversed.
  std::vector<std::size_t> judged_with(n * n, 0), reversed_with(n * n, 0);
  std::vector<std::array<int, 3>> reversed_list;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        const int os = turn(s, Ns, i, j, k);
        if (os == 0) continue;
        const int ot = turn(t, Nt, i, j, k);
        if (ot == 0) continue;
        ++report.judged_triples;
        const bool flip = os != ot;
        report.reversed_triples += flip;
        if (flip) reversed_list.push_back({static_cast<int>(i), static_cast<int>(j), static_cast<int>(k)});
        for (const std::size_t q : {i, j, k}) {
          ++judged[q];
          reversed[q] += flip;
        }
        for (const std::size_t e : {i * n + j, i * n + k, j * n + k}) {
          ++judged_with[e];
          reversed_with[e] += flip;
        }
      }
  std::vector<double> share(n, 0);
  bool any = false;
  for (std::size_t q = 0; q < n; ++q) {
    if (judged[q] < options.min_judged) continue;
    share[q] = static_cast<double>(reversed[q]) / static_cast<double>(judged[q]);
    report.worst_share = std::max(report.worst_share, share[q]);
    any = any || share[q] > options.reversed_share;
  }
  if (!any) return report;
  // Something is reversed. The set is inconsistent when that is explained: exchanging two pairs'
  // targets (left and right) takes away at least half of the reversed triples, or most of the set is
  // reversed (the target is the source's mirror image: then the pairs most involved are named). A consistent set in a very different pose reverses a few
  // triples around one landmark that no exchange explains: man -> bull (a man's hands at his hips, a
  // bull's hooves past its lowered muzzle) has 7 of 30 reversed around 'front left foot', and the best
  // exchange leaves 5; every left-right swap of the examples' sets is taken back by one exchange.
  const auto turn_on = [&](const std::vector<Eigen::Vector3d>& x, std::size_t i, std::size_t j, std::size_t k,
                           bool on_target) { return turn(x, on_target ? Nt : Ns, i, j, k); };
  report.reversed_pairs = explaining_swaps(s, t, turn_on, report.reversed_triples);
  if (!report.reversed_pairs.empty() || 2 * report.reversed_triples <= report.judged_triples) return report;
  // The pairs to blame: the fewest that take part in every reversed triple, most involved first, while
  // each still has a good part of its own triples reversed. A swap of two pairs' targets reverses only
  // triples with one of the two in them.
  while (!reversed_list.empty()) {
    std::vector<std::size_t> count(n, 0);
    for (const auto& triple : reversed_list)
      for (const int q : triple) ++count[static_cast<std::size_t>(q)];
    const int most = static_cast<int>(std::max_element(count.begin(), count.end()) - count.begin());
    if (share[static_cast<std::size_t>(most)] <= 0.5 * options.reversed_share) break;
    report.reversed_pairs.push_back(most);
    reversed_list.erase(std::remove_if(reversed_list.begin(), reversed_list.end(),
                                       [most](const auto& t) { return std::find(t.begin(), t.end(), most) != t.end(); }),
                        reversed_list.end());
  }
  // A blamed pair's swap partner: nearly every triple with both of them in it reversed.
  const std::vector<int> blamed = report.reversed_pairs;
  for (const int b : blamed)
    for (std::size_t q = 0; q < n; ++q) {
      const std::size_t e = std::min<std::size_t>(b, q) * n + std::max<std::size_t>(b, q);
      if (q == static_cast<std::size_t>(b) || judged_with[e] < 2 || 4 * reversed_with[e] <= 3 * judged_with[e] ||
          share[q] <= options.reversed_share)
        continue;
      if (std::find(report.reversed_pairs.begin(), report.reversed_pairs.end(), static_cast<int>(q)) == report.reversed_pairs.end())
        report.reversed_pairs.push_back(static_cast<int>(q));
    }
  return report;
}

LandmarkOrderReport check_landmark_order(const std::vector<FeaturePair>& pairs, const VerticesRef& Vs,
                                         const FacesRef& Fs, const VerticesRef& Vt, const FacesRef& Ft,
                                         WarpDomain domain, const LandmarkOrderOptions& options) {
  const LandmarkOrderReport report = compare_landmark_order(pairs, Vs, Fs, Vt, Ft, domain, options);
  if (report.reversed_pairs.empty()) return report;
  std::vector<int> named = report.reversed_pairs;
  std::sort(named.begin(), named.end());
  std::string names;
  for (std::size_t k = 0; k < named.size(); ++k)
    names += (k == 0 ? "" : k + 1 == named.size() ? " and " : ", ") + pair_label(pairs, static_cast<std::size_t>(named[k]));
  MESHMORPH_REQUIRE(false, InvalidPairsError, "the feature pairs are inconsistent: ", names,
                    named.size() == 1 ? " is" : " are", " in the opposite turning order among the other landmarks on the target (",
                    report.reversed_triples, " of ", report.judged_triples,
                    " landmark triples reversed; left and right swapped?)");
  return report;
}

}  // namespace meshmorph
