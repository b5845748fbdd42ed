#include "engine/sizes.hpp"

#include <cmath>

namespace clogmap::engine {

double sample_diameter(const SizeParams& s, Rng& rng) {
  switch (s.distribution) {
    case SizeDistribution::uniform_diameter:
    case SizeDistribution::uniform_radius:  // a uniform radius is a uniform diameter
      return rng.uniform(s.min_m, s.max_m);
    case SizeDistribution::monodisperse: return s.median_m;
    case SizeDistribution::lognormal:
      for (int attempt = 0; attempt < 1000; ++attempt) {  // clipped to [min, max] by rejection
        const double d = s.median_m * std::exp(s.sigma * rng.normal());
        if (d >= s.min_m && d <= s.max_m) return d;
      }
      return s.median_m;
    case SizeDistribution::table: {
      double total = 0;
      for (const auto& row : s.table) total += row.second;
      double u = rng.uniform() * total;
      for (const auto& [diameter, fraction] : s.table) {
        if (u < fraction) return diameter;
        u -= fraction;
      }
      for (auto it = s.table.rbegin(); it != s.table.rend(); ++it)
        if (it->second > 0) return it->first;
    }
  }
  return s.median_m;
}

}  // namespace clogmap::engine
