#pragma once

#include <string>

namespace meshmorph {

// The fourteen radial basis functions of thesis Table V.1, in its order. The compactly supported ones
// (rows 1-8) take h = x / r and vanish for h >= 1; the global ones take x / r as well, so that r
// is a length scale for all of them.
enum class RadialBasis {
  kCpC0,      // (1-h)^2
  kCpC2,      // (1-h)^4 (4h+1)
  kCpC4,      // (1-h)^6 (35h^2/3 + 6h + 1)
  kCpC6,      // (1-h)^8 (32h^3 + 25h^2 + 8h + 1)
  kCtpsC0,    // (1-h)^5
  kCtpsC1,    // 1 + 80h^2/3 - 40h^3 + 15h^4 - 8h^5/3 + 20h^2 log h
  kCtpsC2a,   // 1 - 30h^2 - 10h^3 + 45h^4 - 6h^5 - 60h^3 log h   (the default, §V.5)
  kCtpsC2b,   // 1 - 20h^2 + 80h^3 - 45h^4 - 16h^5 + 60h^4 log h
  kTps,       // x^2 log x
  kMqb,       // sqrt(a^2 + x^2), a = 1
  kImqb,      // 1 / sqrt(a^2 + x^2), a = 1
  kQuadric,   // 1 + x^2
  kInverseQuadric,  // 1 / (1 + x^2)
  kGaussian,  // exp(-x^2)
};

constexpr int kRadialBasisCount = 14;

// phi(distance / radius) of the chosen function.
double radial_basis(RadialBasis basis, double distance, double radius);
bool has_compact_support(RadialBasis basis);
// Short names for options and tables: "cp-c0", ..., "ctps-c2a", "ctps-c2b", "tps", "mqb", "imqb",
// "quadric", "inverse-quadric", "gaussian".
const char* to_string(RadialBasis basis);
RadialBasis parse_radial_basis(const std::string& name);  // throws std::invalid_argument

}  // namespace meshmorph
