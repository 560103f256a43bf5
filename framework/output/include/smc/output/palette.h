#pragma once
/// @file palette.h
/// Colours of a heat map's cells as gnuplot paints them, and the text colour that reads on
/// each.

#include <cstdint>
#include <utility>
#include <vector>

namespace smc::output {

/// A colour as 0xRRGGBB.
using Rgb = std::uint32_t;

/// A gnuplot `set palette defined`: (position in [0, 1], colour) stops, positions rising.
using Palette = std::vector<std::pair<double, Rgb>>;

/// The colour of `palette` at `fraction` of the colour range, linear in R, G and B between
/// the stops as gnuplot paints it; clamped to [0, 1], a NaN fraction gives the first stop.
/// An empty palette gives white.
Rgb palette_colour(const Palette& palette, double fraction);

/// The relative luminance of `colour` (WCAG 2: sRGB decoded, 0.2126 R + 0.7152 G + 0.0722 B),
/// 0 for black to 1 for white.
double relative_luminance(Rgb colour);

/// The text colour that reads best on `background`: white (0xFFFFFF) where its contrast
/// ratio with the background is higher than black's (luminance below about 0.18), else black.
Rgb text_colour_on(Rgb background);

}  // namespace smc::output
