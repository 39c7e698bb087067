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
  // Powers by multiplication: this runs once per vertex and control in every warp step.
  const double h2 = h * h, h3 = h2 * h, h4 = h3 * h, h5 = h4 * h;
  const double u2 = u * u, u4 = u2 * u2;
  switch (basis) {
    case RadialBasis::kCpC0:
      return u * u;
    case RadialBasis::kCpC2:
      return u4 * (4 * h + 1);
    case RadialBasis::kCpC4:
      return u4 * u2 * (35 * h2 / 3 + 6 * h + 1);
    case RadialBasis::kCpC6:
      return u4 * u4 * (32 * h3 + 25 * h2 + 8 * h + 1);
    case RadialBasis::kCtpsC0:
      return u4 * u;
    case RadialBasis::kCtpsC1:
      return 1 + 80 * h2 / 3 - 40 * h3 + 15 * h4 - 8 * h5 / 3 + 20 * h2 * log_h;
    case RadialBasis::kCtpsC2a:
      return 1 - 30 * h2 - 10 * h3 + 45 * h4 - 6 * h5 - 60 * h3 * log_h;
    case RadialBasis::kCtpsC2b:
      return 1 - 20 * h2 + 80 * h3 - 45 * h4 - 16 * h5 + 60 * h4 * log_h;
    case RadialBasis::kTps:
      return h2 * log_h;
    case RadialBasis::kMqb:
      return std::sqrt(1 + h2);
    case RadialBasis::kImqb:
      return 1 / std::sqrt(1 + h2);
    case RadialBasis::kQuadric:
      return 1 + h2;
    case RadialBasis::kInverseQuadric:
      return 1 / (1 + h2);
    case RadialBasis::kGaussian:
      return std::exp(-h2);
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
