#pragma once

//! \file Texture images for texture mapping through a parameterization (the seed's
//! `-textureMapping image coordsFile`): loading through stb_image, a procedural checkerboard, and
//! checks on texture coordinates.
//!
//! Conventions: pixels are RGBA8, rows stored top row first as in the image file. Texture
//! coordinates put (0,0) at the image's bottom-left corner and (1,1) at its top-right (OpenGL's
//! convention when rows are uploaded bottom row first; see flipped_vertically). Coordinates
//! outside [0,1] are allowed and wrap around (repeat), so a chart larger than the unit square,
//! such as the unit circle of a harmonic map, tiles the image.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/geometry/core/types.h"

namespace lapedit {

struct Texture {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;  //!< width·height·4 bytes, row-major, top row first

    bool empty() const { return width == 0 || height == 0; }
    //! The pixel in column x, row y (row 0 at the top).
    std::array<std::uint8_t, 4> pixel(int x, int y) const {
        const std::uint8_t* p = rgba.data() + 4 * (static_cast<size_t>(y) * width + x);
        return {p[0], p[1], p[2], p[3]};
    }
};

//! Reads a PNG, JPEG, BMP, TGA, GIF (first frame), PSD, HDR (tone-clamped) or PNM image and
//! converts it to RGBA8 (grey gets replicated, a missing alpha becomes 255).
//! \throw IOException naming the file and the reason (cannot open, or stb_image's reason such
//! as "bad png sig" / "unknown image type").
Texture load_texture(const std::string& path);

//! A size by size checkerboard of squares by squares cells, light where the cell's
//! (column + row) is even, dark elsewhere; opaque. Cell k spans pixels [k·size/squares,
//! (k+1)·size/squares), so cells differ by at most one pixel when squares does not divide size.
//! \throw InvalidInputException if size or squares is not positive or squares > size.
Texture checkerboard_texture(int size = 512, int squares = 8);

//! The same image upside down (rows bottom first), e.g. for a GL upload that wants v = 0 at
//! the first row.
Texture flipped_vertically(const Texture& texture);

//! Nearest-texel lookup with repeat wrapping: u to the right, v up from the bottom row (the
//! convention of the file comment). The CPU reference of what a renderer shows.
//! \throw InvalidInputException for an empty texture or non-finite coordinates.
std::array<std::uint8_t, 4> sample_nearest(const Texture& texture, double u, double v);

//! Checks texture coordinates before they are used: uv is num_vertices by 2 and finite. Values
//! outside [0,1] are fine (they wrap). `source` names where they came from (a file, a method)
//! for the message.
//! \throw InvalidInputException naming `source`, the expected and actual shape, or the first
//! vertex with a non-finite coordinate.
void validate_texture_coordinates(const MatrixXd& uv, int num_vertices, const std::string& source);

}  // namespace lapedit
