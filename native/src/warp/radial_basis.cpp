#include "meshmorph/warp/radial_basis.h"

#include <cmath>
#include <stdexcept>

namespace meshmorph {

double radial_basis(RadialBasis basis, double distance, double radius) {
  const double h = distance / radius;
  if (has_compact_support(basis) && h >= 1.0) return 0.0;
  // h^k log h -> 0 as h -> 0 for k >= 1, so the log terms are taken as 0 at the centre.
  const double log_h = h > 0 ? std::log(h) : 0.0;
  const double u = 1.0 - h;
  switch (basis) {
    case RadialBasis::kCpC0:
      return u * u;
    case RadialBasis::kCpC2:
      return std::pow(u, 4) * (4 * h + 1);
    case RadialBasis::kCpC4:
      return std::pow(u, 6) * (35 * h * h / 3 + 6 * h + 1);
    case RadialBasis::kCpC6:
      return std::pow(u, 8) * (32 * h * h * h + 25 * h * h + 8 * h + 1);
    case RadialBasis::kCtpsC0:
      return std::pow(u, 5);
    case RadialBasis::kCtpsC1:
      return 1 + 80 * h * h / 3 - 40 * std::pow(h, 3) + 15 * std::pow(h, 4) - 8 * std::pow(h, 5) / 3 +
             20 * h * h * log_h;
    case RadialBasis::kCtpsC2a:
      return 1 - 30 * h * h - 10 * std::pow(h, 3) + 45 * std::pow(h, 4) - 6 * std::pow(h, 5) -
             60 * std::pow(h, 3) * log_h;
    case RadialBasis::kCtpsC2b:
      return 1 - 20 * h * h + 80 * std::pow(h, 3) - 45 * std::pow(h, 4) - 16 * std::pow(h, 5) +
             60 * std::pow(h, 4) * log_h;
    case RadialBasis::kTps:
      return h * h * log_h;
    case RadialBasis::kMqb:
      return std::sqrt(1 + h * h);
    case RadialBasis::kImqb:
      return 1 / std::sqrt(1 + h * h);
    case RadialBasis::kQuadric:
      return 1 + h * h;
    case RadialBasis::kInverseQuadric:
      return 1 / (1 + h * h);
    case RadialBasis::kGaussian:
      return std::exp(-h * h);
  }
  return 0.0;
}

bool has_compact_support(RadialBasis basis) { return static_cast<int>(basis) <= static_cast<int>(RadialBasis::kCtpsC2b); }

const char* to_string(RadialBasis basis) {
  static const char* const names[kRadialBasisCount] = {"cp-c0", "cp-c2", "cp-c4", "cp-c6", "ctps-c0",
                                                        "ctps-c1", "ctps-c2a", "ctps-c2b", "tps", "mqb",
                                                        "imqb", "quadric", "inverse-quadric", "gaussian"};
  return names[static_cast<int>(basis)];
}

RadialBasis parse_radial_basis(const std::string& name) {
  for (int k = 0; k < kRadialBasisCount; ++k)
    if (name == to_string(static_cast<RadialBasis>(k))) return static_cast<RadialBasis>(k);
  throw std::invalid_argument("unknown radial basis '" + name + "' (cp-c0, cp-c2, cp-c4, cp-c6, ctps-c0, ctps-c1, "
                              "ctps-c2a, ctps-c2b, tps, mqb, imqb, quadric, inverse-quadric, gaussian)");
}

}  // namespace meshmorph
