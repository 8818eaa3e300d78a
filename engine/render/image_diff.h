#pragma once

//! \file Comparing two images with tolerances: golden-image tests and session screenshot
//! diffs. GL-free.

#include <string>

#include "engine/render/image.h"

namespace lapedit {

struct ImageDiffOptions {
    //! A pixel differs when one of its channels differs by more than this (0..255).
    int channel_threshold = 8;
    //! The images match when at most this fraction of the pixels differ.
    double max_differing_fraction = 0.002;
};

struct ImageDiffResult {
    bool same_size = false;
    int differing_pixels = 0;
    double differing_fraction = 1.0;
    //! Largest absolute channel difference over the whole image.
    int max_channel_difference = 0;
    //! Same size and differing_fraction <= max_differing_fraction.
    bool match = false;
    //! The expected image dimmed to grey with the differing pixels in red (the size of
    //! `expected`; empty when the sizes differ).
    Image diff;

    //! One line for a test log: sizes, count and fraction of differing pixels, max difference.
    std::string summary() const;
};

//! Compares `actual` against `expected`.
ImageDiffResult compare_images(const Image& expected, const Image& actual,
                               const ImageDiffOptions& options = {});

//! True when every pixel has the same colour (a blank render).
bool is_uniform(const Image& image);

//! Number of distinct RGB colours, counted up to `limit` (a cheap "is anything drawn" check).
int count_colors(const Image& image, int limit = 1 << 20);

}  // namespace lapedit
