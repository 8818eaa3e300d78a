#include "app/lapedit/bench_plot.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

// Debian's libstb holds the implementation (lapedit::stb links it).
#include <stb_image_write.h>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {

namespace {

// 5×7 glyphs, one byte per row, bit 4 the leftmost pixel.
struct Glyph {
    char c;
    std::uint8_t rows[7];
};
constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}},
    {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
    {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
    {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
    {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
    {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}},
    {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
    {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
    {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}},
    {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
    {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'/', {0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
};

class Canvas {
public:
    Canvas(int w, int h) : w_(w), h_(h), rgb_(static_cast<size_t>(w) * h * 3, 255) {}

    void pixel(int x, int y, std::array<std::uint8_t, 3> c) {
        if (x < 0 || y < 0 || x >= w_ || y >= h_)
            return;
        std::uint8_t* p = &rgb_[(static_cast<size_t>(y) * w_ + x) * 3];
        p[0] = c[0];
        p[1] = c[1];
        p[2] = c[2];
    }

    void rect(int x0, int y0, int x1, int y1, std::array<std::uint8_t, 3> c) {
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x)
                pixel(x, y, c);
    }

    // A line `width` pixels wide; with `dashed`, 8 pixels on and 6 off along its length.
    void line(double x0, double y0, double x1, double y1, std::array<std::uint8_t, 3> c, int width,
              bool dashed, double& phase) {
        const double length = std::hypot(x1 - x0, y1 - y0);
        const int steps = std::max(1, static_cast<int>(length * 2));
        for (int s = 0; s <= steps; ++s) {
            const double t = static_cast<double>(s) / steps;
            const double along = phase + t * length;
            if (dashed && std::fmod(along, 14.0) > 8.0)
                continue;
            const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0)));
            const int y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
            rect(x - width / 2, y - width / 2, x + (width - 1) / 2, y + (width - 1) / 2, c);
        }
        phase += length;
    }

    // Text at (x, y) (top left), `scale` pixels per font pixel; returns the width drawn.
    int text(int x, int y, const std::string& s, int scale, std::array<std::uint8_t, 3> c) {
        int cx = x;
        for (const char ch : s) {
            const char up = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
            for (const Glyph& g : kFont) {
                if (g.c != up)
                    continue;
                for (int r = 0; r < 7; ++r)
                    for (int b = 0; b < 5; ++b)
                        if (g.rows[r] & (0x10 >> b))
                            rect(cx + b * scale, y + r * scale, cx + (b + 1) * scale - 1,
                                 y + (r + 1) * scale - 1, c);
            }
            cx += 6 * scale;
        }
        return cx - x;
    }

    void save(const std::string& path) const {
        if (!stbi_write_png(path.c_str(), w_, h_, 3, rgb_.data(), w_ * 3)) {
            throw IOException("write_log_log_plot: cannot write '" + path + "'");
        }
    }

private:
    int w_, h_;
    std::vector<std::uint8_t> rgb_;
};

bool usable(double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && x > 0 && y > 0;
}

std::string decade_label(int e) {
    // 1e-3 .. 1e6 as plain numbers where short, else as 1E<e>.
    static const char* names[] = {"0.001", "0.01", "0.1", "1", "10", "100", "1000"};
    if (e >= -3 && e <= 3)
        return names[e + 3];
    if (e >= 4 && e <= 6)
        return std::string("1") + std::string(static_cast<size_t>(e - 3), '0') + "K";
    return "1E" + std::to_string(e);
}

// The plot area in pixels and the whole decades around the data, log-log.
struct Axes {
    static constexpr int W = 1100, H = 700;
    static constexpr int left = 90, right = 360, top = 50, bottom = 70;
    static constexpr int pw = W - left - right, ph = H - top - bottom;
    int ex0 = 0, ex1 = 1, ey0 = 0, ey1 = 1;
    double px(double x) const { return left + (std::log10(x) - ex0) / (ex1 - ex0) * pw; }
    double py(double y) const { return top + ph - (std::log10(y) - ey0) / (ey1 - ey0) * ph; }
};

Axes axes_of(const std::vector<PlotSeries>& series) {
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (const PlotSeries& s : series) {
        for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
            if (!usable(s.x[i], s.y[i]))
                continue;
            xmin = std::min(xmin, s.x[i]);
            xmax = std::max(xmax, s.x[i]);
            ymin = std::min(ymin, s.y[i]);
            ymax = std::max(ymax, s.y[i]);
        }
    }
    if (xmin > xmax) {  // nothing to draw: an empty frame
        xmin = 1e4;
        xmax = 1e6;
        ymin = 1;
        ymax = 100;
    }
    Axes a;
    a.ex0 = static_cast<int>(std::floor(std::log10(xmin)));
    a.ex1 = std::max(a.ex0 + 1, static_cast<int>(std::ceil(std::log10(xmax))));
    a.ey0 = static_cast<int>(std::floor(std::log10(ymin)));
    a.ey1 = std::max(a.ey0 + 1, static_cast<int>(std::ceil(std::log10(ymax))));
    return a;
}

constexpr std::array<std::uint8_t, 3> kBlack{0, 0, 0};

// The minor lines (2..9 of each decade), then the decades with their labels.
void draw_grid(Canvas& canvas, const Axes& a) {
    const std::array<std::uint8_t, 3> grid{220, 220, 220}, minor{240, 240, 240};
    const int left = Axes::left, top = Axes::top, pw = Axes::pw, ph = Axes::ph;
    for (int e = a.ex0; e < a.ex1; ++e) {
        for (int m = 2; m < 10; ++m) {
            const int x = static_cast<int>(a.px(m * std::pow(10.0, e)));
            canvas.rect(x, top, x, top + ph, minor);
        }
    }
    for (int e = a.ey0; e < a.ey1; ++e) {
        for (int m = 2; m < 10; ++m) {
            const int y = static_cast<int>(a.py(m * std::pow(10.0, e)));
            canvas.rect(left, y, left + pw, y, minor);
        }
    }
    for (int e = a.ex0; e <= a.ex1; ++e) {
        const int x = static_cast<int>(a.px(std::pow(10.0, e)));
        canvas.rect(x, top, x, top + ph, grid);
        const std::string label = decade_label(e);
        canvas.text(x - static_cast<int>(label.size()) * 6, top + ph + 10, label, 2, kBlack);
    }
    for (int e = a.ey0; e <= a.ey1; ++e) {
        const int y = static_cast<int>(a.py(std::pow(10.0, e)));
        canvas.rect(left, y, left + pw, y, grid);
        const std::string label = decade_label(e);
        canvas.text(left - 10 - static_cast<int>(label.size()) * 12, y - 7, label, 2, kBlack);
    }
}

// The frame round the plot area, the title and the axis labels.
void draw_frame(Canvas& canvas, const std::string& title, const std::string& x_label,
                const std::string& y_label) {
    const int left = Axes::left, top = Axes::top, pw = Axes::pw, ph = Axes::ph;
    double phase = 0;
    canvas.line(left, top, left + pw, top, kBlack, 1, false, phase);
    canvas.line(left, top + ph, left + pw, top + ph, kBlack, 1, false, phase);
    canvas.line(left, top, left, top + ph, kBlack, 1, false, phase);
    canvas.line(left + pw, top, left + pw, top + ph, kBlack, 1, false, phase);
    canvas.text(left, 15, title, 3, kBlack);
    canvas.text(left + pw / 2 - static_cast<int>(x_label.size()) * 6, Axes::H - 30, x_label, 2,
                kBlack);
    canvas.text(10, top - 25, y_label, 2, kBlack);
}

// A square marker centred on (x, y); an open one keeps a white centre.
void draw_marker(Canvas& canvas, double x, double y, const PlotSeries& s) {
    const int cx = static_cast<int>(x), cy = static_cast<int>(y);
    canvas.rect(cx - 4, cy - 4, cx + 4, cy + 4, s.rgb);
    if (s.hollow)
        canvas.rect(cx - 2, cy - 2, cx + 2, cy + 2, {255, 255, 255});
}

bool has_points(const PlotSeries& s) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (usable(s.x[i], s.y[i]))
            return true;
    }
    return false;
}

// One series (its points joined, a marker at each) and its legend entry at `legend_y`.
void draw_series(Canvas& canvas, const Axes& a, const PlotSeries& s, int legend_y) {
    double x_prev = 0, y_prev = 0, phase = 0;
    bool have_prev = false;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (!usable(s.x[i], s.y[i]))
            continue;
        const double x = a.px(s.x[i]), y = a.py(s.y[i]);
        if (have_prev)
            canvas.line(x_prev, y_prev, x, y, s.rgb, 3, s.dashed, phase);
        x_prev = x;
        y_prev = y;
        have_prev = true;
    }
    // The markers over every line of the series, so an open one stays open.
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (usable(s.x[i], s.y[i]))
            draw_marker(canvas, a.px(s.x[i]), a.py(s.y[i]), s);
    }
    const int legend_x = Axes::left + Axes::pw;
    double legend_phase = 0;
    canvas.line(legend_x + 15, legend_y + 7, legend_x + 55, legend_y + 7, s.rgb, 3, s.dashed,
                legend_phase);
    draw_marker(canvas, legend_x + 35, legend_y + 7, s);
    canvas.text(legend_x + 62, legend_y, s.label, 2, kBlack);
}

}  // namespace

void write_log_log_plot(const std::string& path, const std::string& title,
                        const std::string& x_label, const std::string& y_label,
                        const std::vector<PlotSeries>& series) {
    Canvas canvas(Axes::W, Axes::H);
    const Axes axes = axes_of(series);
    draw_grid(canvas, axes);
    draw_frame(canvas, title, x_label, y_label);
    int legend_y = Axes::top + 10;
    for (const PlotSeries& s : series) {
        if (!has_points(s))
            continue;
        draw_series(canvas, axes, s, legend_y);
        legend_y += 26;
    }
    canvas.save(path);
}

}  // namespace lapedit
