#include "engine/render/colormap.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lapedit {

namespace {

using Rgb = std::array<double, 3>;

// Viridis sampled at t = 0, 0.1, ..., 1 (matplotlib's published key colours); the table
// interpolates between them, which stays within a few 8-bit steps of the full map.
constexpr std::array<std::uint32_t, 11> kViridisKeys = {0x440154, 0x482475, 0x414487, 0x355f8d,
                                                        0x2a788e, 0x21918c, 0x22a884, 0x44bf70,
                                                        0x7ad151, 0xbddf26, 0xfde725};

Rgb from_hex(std::uint32_t hex) {
    return {((hex >> 16) & 0xff) / 255.0, ((hex >> 8) & 0xff) / 255.0, (hex & 0xff) / 255.0};
}

Rgb viridis(double t) {
    const double x = t * (kViridisKeys.size() - 1);
    const int i = std::min(static_cast<int>(x), static_cast<int>(kViridisKeys.size()) - 2);
    const double f = x - i;
    const Rgb a = from_hex(kViridisKeys[i]), b = from_hex(kViridisKeys[i + 1]);
    return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])};
}

// --- Moreland, "Diverging Color Maps for Scientific Visualization" (2009): sRGB -> CIELAB
// (D65) -> Msh polar coordinates, interpolated with a white midpoint and hue spin. ---
constexpr double kWhite[3] = {0.95047, 1.0, 1.08883};

double to_linear(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double to_srgb(double c) {
    c = std::clamp(c, 0.0, 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}
double lab_f(double t) {
    return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0;
}
double lab_finv(double t) {
    return t > 0.206893 ? t * t * t : (t - 16.0 / 116.0) / 7.787;
}

Rgb srgb_to_msh(const Rgb& c) {
    const double r = to_linear(c[0]), g = to_linear(c[1]), b = to_linear(c[2]);
    const double x = 0.4124 * r + 0.3576 * g + 0.1805 * b;
    const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    const double z = 0.0193 * r + 0.1192 * g + 0.9505 * b;
    const double fx = lab_f(x / kWhite[0]), fy = lab_f(y / kWhite[1]), fz = lab_f(z / kWhite[2]);
    const double L = 116.0 * fy - 16.0, A = 500.0 * (fx - fy), B = 200.0 * (fy - fz);
    const double m = std::sqrt(L * L + A * A + B * B);
    return {m, std::acos(L / m), std::atan2(B, A)};
}

Rgb msh_to_srgb(const Rgb& msh) {
    const double L = msh[0] * std::cos(msh[1]);
    const double A = msh[0] * std::sin(msh[1]) * std::cos(msh[2]);
    const double B = msh[0] * std::sin(msh[1]) * std::sin(msh[2]);
    const double fy = (L + 16.0) / 116.0, fx = fy + A / 500.0, fz = fy - B / 200.0;
    const double x = kWhite[0] * lab_finv(fx), y = kWhite[1] * lab_finv(fy),
                 z = kWhite[2] * lab_finv(fz);
    const double r = 3.2406 * x - 1.5372 * y - 0.4986 * z;
    const double g = -0.9689 * x + 1.8758 * y + 0.0415 * z;
    const double b = 0.0557 * x - 0.2040 * y + 1.0570 * z;
    return {to_srgb(r), to_srgb(g), to_srgb(b)};
}

// Hue of an unsaturated colour next to a saturated one, so the ramp does not bend.
double adjust_hue(const Rgb& saturated, double m_unsaturated) {
    if (saturated[0] >= m_unsaturated)
        return saturated[2];
    const double spin = saturated[1] *
                        std::sqrt(m_unsaturated * m_unsaturated - saturated[0] * saturated[0]) /
                        (saturated[0] * std::sin(saturated[1]));
    return saturated[2] > -std::numbers::pi / 3.0 ? saturated[2] + spin : saturated[2] - spin;
}

Rgb coolwarm(double t) {
    Rgb a = srgb_to_msh(from_hex(0x3b4cc0)), b = srgb_to_msh(from_hex(0xb40426));
    // Distinct saturated ends: go through white at the middle.
    if (a[1] > 0.05 && b[1] > 0.05 && std::abs(a[2] - b[2]) > std::numbers::pi / 3.0) {
        const double mid = std::max({a[0], b[0], 88.0});
        if (t < 0.5) {
            b = {mid, 0.0, 0.0};
            t = 2.0 * t;
        } else {
            a = {mid, 0.0, 0.0};
            t = 2.0 * t - 1.0;
        }
    }
    if (a[1] < 0.05 && b[1] > 0.05)
        a[2] = adjust_hue(b, a[0]);
    else if (b[1] < 0.05 && a[1] > 0.05)
        b[2] = adjust_hue(a, b[0]);
    return msh_to_srgb(
        {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])});
}

Rgb rainbow(double t) {
    // Hue from 0 (red) to 240 degrees (blue) at full saturation and value.
    const double h = 4.0 * t;  // in units of 60 degrees
    const int sector = std::min(static_cast<int>(h), 3);
    const double f = h - sector;
    switch (sector) {
        case 0:
            return {1.0, f, 0.0};  // red -> yellow
        case 1:
            return {1.0 - f, 1.0, 0.0};  // yellow -> green
        case 2:
            return {0.0, 1.0, f};  // green -> cyan
        default:
            return {0.0, 1.0 - f, 1.0};  // cyan -> blue
    }
}

Rgb evaluate(Colormap map, double t) {
    t = std::clamp(std::isnan(t) ? 0.0 : t, 0.0, 1.0);
    switch (map) {
        case Colormap::Viridis:
            return viridis(t);
        case Colormap::Coolwarm:
            return coolwarm(t);
        case Colormap::Reds:
            return {t, 0.0, 0.0};
        case Colormap::ThreeChannel:
            return rainbow(t);
    }
    return {t, t, t};
}

ColormapTable make_table(Colormap map) {
    ColormapTable table{};
    for (int i = 0; i < kColormapSize; ++i) {
        const Rgb c = evaluate(map, i / double(kColormapSize - 1));
        for (int k = 0; k < 3; ++k)
            table[i][k] = static_cast<std::uint8_t>(std::lround(255.0 * c[k]));
        table[i][3] = 255;
    }
    return table;
}

}  // namespace

const ColormapTable& colormap_table(Colormap map) {
    // Immutable tables computed on first use (constant data, not mutable global state).
    static const ColormapTable tables[] = {
        make_table(Colormap::Viridis), make_table(Colormap::Coolwarm), make_table(Colormap::Reds),
        make_table(Colormap::ThreeChannel)};
    return tables[static_cast<int>(map)];
}

std::array<float, 3> colormap_color(Colormap map, double t) {
    const Rgb c = evaluate(map, t);
    return {float(c[0]), float(c[1]), float(c[2])};
}

const NameTable<Colormap>& colormap_names() {
    static const NameTable<Colormap> table = {{Colormap::Viridis, "viridis"},
                                              {Colormap::Coolwarm, "coolwarm"},
                                              {Colormap::Reds, "reds"},
                                              {Colormap::ThreeChannel, "three_channel"}};
    return table;
}

std::string_view colormap_name(Colormap map) {
    return name_in(colormap_names(), map);
}

std::optional<Colormap> colormap_from_name(std::string_view name) {
    return find_name(colormap_names(), name);
}

}  // namespace lapedit
