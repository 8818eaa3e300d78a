#pragma once

//! \file Colormaps for per-vertex scalar fields. GL-free: the renderer uploads the tables as a
//! 1D texture and looks the value up per fragment (so a field is never interpolated as colour).

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "engine/geometry/core/enum_names.h"

namespace lapedit {

enum class Colormap {
    //! Perceptually uniform, dark purple -> green -> yellow (matplotlib's default).
    Viridis,
    //! Moreland's diverging blue -> grey -> red, interpolated in his Msh colour space.
    Coolwarm,
    //! The first seed's `-drawReds`: black -> red, "easier to tell the absolute value".
    Reds,
    //! The first seed's default three-channel map: red (low) -> green -> blue (high).
    ThreeChannel,
};

//! Number of entries of a table (the 1D texture width).
inline constexpr int kColormapSize = 256;

using ColormapTable = std::array<std::array<std::uint8_t, 4>, kColormapSize>;

//! RGBA8 table of `map`, entry 0 for the minimum of the range, the last for the maximum.
const ColormapTable& colormap_table(Colormap map);

//! Colour of t in [0, 1] (clamped) as linear-interpolated sRGB components in [0, 1].
std::array<float, 3> colormap_color(Colormap map, double t);

//! The name table (enum_names.h), in the order the Fields panel lists them: "viridis",
//! "coolwarm", "reds", "three_channel" (sessions and the panels use these names).
const NameTable<Colormap>& colormap_names();
std::string_view colormap_name(Colormap map);
//! The inverse of colormap_name; nullopt for an unknown name.
std::optional<Colormap> colormap_from_name(std::string_view name);

}  // namespace lapedit
