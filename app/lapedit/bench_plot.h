#pragma once

//! \file The figure of `lapedit bench --plot`: times against vertex counts on log-log axes, one
//! polyline per series, with a legend; written as PNG through stb_image_write. Text is drawn
//! with a built-in 5×7 capitals font (labels are shown upper case). The same series give the
//! same bytes.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace lapedit {

struct PlotSeries {
    std::string label;
    std::vector<double> x;  //!< positive; points with a non-positive or non-finite x or y are
    std::vector<double> y;  //!< left out
    std::array<std::uint8_t, 3> rgb{0, 0, 0};
    bool dashed = false;  //!< references (limits, other libraries) dashed, lapedit solid
    bool hollow = false;  //!< open square markers (the editor's path), else filled
};

//! Draws `series` in order, each with its legend entry; a series without a point to draw is
//! left out, legend entry included.
//! \throw IOException if the file cannot be written.
void write_log_log_plot(const std::string& path, const std::string& title,
                        const std::string& x_label, const std::string& y_label,
                        const std::vector<PlotSeries>& series);

}  // namespace lapedit
