#include <smc/output/palette.h>

#include <algorithm>
#include <cmath>

namespace smc::output {

namespace {

double channel(Rgb colour, int shift) {
  return static_cast<double>((colour >> shift) & 0xFF);
}

}  // namespace

Rgb palette_colour(const Palette& palette, double fraction) {
  if (palette.empty()) return 0xFFFFFF;
  const double f = std::isnan(fraction) ? 0.0 : std::clamp(fraction, 0.0, 1.0);
  if (f <= palette.front().first) return palette.front().second;
  for (std::size_t i = 1; i < palette.size(); ++i) {
    const auto& [x0, c0] = palette[i - 1];
    const auto& [x1, c1] = palette[i];
    if (f > x1) continue;
    const double w = x1 > x0 ? (f - x0) / (x1 - x0) : 1.0;
    Rgb out = 0;
    for (int shift : {16, 8, 0}) {
      const double v = channel(c0, shift) + w * (channel(c1, shift) - channel(c0, shift));
      out |= static_cast<Rgb>(std::lround(std::clamp(v, 0.0, 255.0))) << shift;
    }
    return out;
  }
  return palette.back().second;
}

double relative_luminance(Rgb colour) {
  const auto linear = [&](int shift) {
    const double c = channel(colour, shift) / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  };
  return 0.2126 * linear(16) + 0.7152 * linear(8) + 0.0722 * linear(0);
}

Rgb text_colour_on(Rgb background) {
  // Contrast ratios (L1 + 0.05) / (L2 + 0.05) with white (L = 1) and with black (L = 0).
  const double l = relative_luminance(background);
  const double with_white = 1.05 / (l + 0.05), with_black = (l + 0.05) / 0.05;
  return with_white > with_black ? 0xFFFFFF : 0x000000;
}

}  // namespace smc::output
