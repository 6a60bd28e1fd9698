#include "reconstruction/cable_color_classes.h"

#include <cmath>

namespace twin {

double colorDistance(const Rgb8& a, const Rgb8& b) {
  double s = 0.0;
  for (std::size_t c = 0; c < 3; ++c) {
    const double d = double(a[c]) - double(b[c]);
    s += d * d;
  }
  return std::sqrt(s);
}

std::vector<std::vector<std::size_t>> classifyByColor(const std::vector<Rgb8>& colors,
                                                      const std::vector<std::size_t>& candidates,
                                                      const std::vector<CableColorTarget>& targets) {
  std::vector<std::vector<std::size_t>> classes(targets.size());
  for (std::size_t i : candidates) {
    int best = -1;
    double best_d = 0.0;
    for (std::size_t t = 0; t < targets.size(); ++t) {
      const double d = colorDistance(colors[i], targets[t].color);
      if (d < targets[t].tolerance && (best < 0 || d < best_d)) {
        best = int(t);
        best_d = d;
      }
    }
    if (best >= 0) classes[std::size_t(best)].push_back(i);
  }
  return classes;
}

}  // namespace twin
