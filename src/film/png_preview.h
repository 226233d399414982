// PNGs of a film through OpenImageIO, written atomically: the sRGB 8-bit preview of its
// mean, and a heat map of its sample counts (log scale, inferno colours, from the fewest
// to the most samples any pixel has).
#pragma once

#include <string>

#include "film/film.h"

namespace pmj {

void write_png_preview(const std::string& path, const Film& film, float exposure_stops);
void write_spp_heat_map(const std::string& path, const Film& film);

}  // namespace pmj
