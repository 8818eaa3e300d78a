#include "ui/panels/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "engine/scene/document_scene.h"

namespace lapedit::ui {

float Histogram::max_count() const {
    float m = 0;
    for (const float c : counts)
        m = std::max(m, c);
    return m;
}

int Histogram::total() const {
    double t = 0;
    for (const float c : counts)
        t += c;
    return static_cast<int>(t);
}

Histogram histogram(const VectorXd& values, int bins, double lo, double hi) {
    Histogram h;
    h.lo = lo;
    h.hi = hi;
    h.counts.assign(static_cast<size_t>(std::max(bins, 1)), 0.0f);
    const int n = static_cast<int>(h.counts.size());
    const double width = (hi - lo) / n;
    for (const double x : values) {
        if (!std::isfinite(x)) {
            ++h.skipped;
        } else if (x < lo) {
            ++h.below;
        } else if (x > hi) {
            ++h.above;
        } else {
            const int k = std::min(n - 1, static_cast<int>((x - lo) / width));
            h.counts[static_cast<size_t>(k)] += 1.0f;
        }
    }
    return h;
}

Histogram angle_distortion_histogram(const DistortionReport& report, int bins) {
    const double hi = std::max(report.angle.p99, 1.01);
    return histogram(report.angle_distortion, bins, 1.0, hi);
}

Histogram area_distortion_histogram(const DistortionReport& report, int bins) {
    // log2(0) of a degenerate uv triangle is -inf: skipped, like the NaN of a degenerate face.
    const VectorXd logs = report.area_distortion.array().log() / std::log(2.0);
    const double p99 = report.area_symmetric.p99;
    const double half = std::max(p99 > 0 ? std::log2(p99) : 0.0, 0.01);
    return histogram(logs, bins, -half, half);
}

namespace {

// Whether `w` still refers to the object `s` owns (an expired one never does).
template <class T>
bool same_object(const std::weak_ptr<T>& w, const std::shared_ptr<T>& s) {
    return !w.expired() && !w.owner_before(s) && !s.owner_before(w);
}

}  // namespace

bool update_field_range(FieldRangeCache& cache, const std::shared_ptr<const VectorXd>& values,
                        const FieldSettings& settings) {
    if (!values)
        return false;
    if (same_object(cache.values, values) && cache.mode == settings.range &&
        cache.percentile == settings.percentile && cache.min == settings.min &&
        cache.max == settings.max) {
        return false;
    }
    cache.values = values;
    cache.mode = settings.range;
    cache.percentile = settings.percentile;
    cache.min = settings.min;
    cache.max = settings.max;
    cache.shown = field_range(*values, settings);
    cache.lo = INFINITY;
    cache.hi = -INFINITY;
    cache.finite = 0;
    for (const double v : *values) {
        if (std::isfinite(v)) {
            cache.lo = std::min(cache.lo, v);
            cache.hi = std::max(cache.hi, v);
            ++cache.finite;
        }
    }
    return true;
}

bool update_distortion_histograms(DistortionHistograms& cache,
                                  const std::shared_ptr<const DistortionReport>& report, int bins) {
    if (!report || (same_object(cache.report, report) && cache.bins == bins))
        return false;
    cache.report = report;
    cache.bins = bins;
    cache.angle = angle_distortion_histogram(*report, bins);
    cache.area = area_distortion_histogram(*report, bins);
    return true;
}

double PlotFrame::x(int i) const {
    if (n <= 1)
        return 0.5 * (x0 + x1);
    return x0 + (x1 - x0) * i / (n - 1);
}

double PlotFrame::y(double v) const {
    return y1 - (y1 - y0) * (v - lo) / (hi - lo);
}

int PlotFrame::nearest(double px) const {
    if (n <= 1 || !(x1 > x0))
        return 0;
    const double t = (px - x0) / (x1 - x0) * (n - 1);
    return std::clamp(static_cast<int>(std::lround(t)), 0, n - 1);
}

std::pair<double, double> finite_range(const std::vector<double>& values) {
    double lo = INFINITY, hi = -INFINITY;
    for (const double v : values) {
        if (std::isfinite(v)) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    }
    if (!(lo <= hi))
        return {0.0, 1.0};
    if (!(hi > lo))
        return {lo - 0.5, lo + 0.5};
    return {lo, hi};
}

std::vector<double> log10_values(const std::vector<double>& values) {
    std::vector<double> out;
    out.reserve(values.size());
    for (const double v : values)
        out.push_back(v > 0 ? std::log10(v) : std::nan(""));
    return out;
}

namespace {

std::string format_number(const char* format, double v) {
    char text[32];
    std::snprintf(text, sizeof(text), format, v);
    return text;
}

// The widget shows the held value while active and the document's otherwise; the value is
// committed only on the frame ImGui reports the edit finished.
template <class Widget>
bool held_value(SliderDraft& draft, double current, Widget widget) {
    double v = draft.active ? draft.value : current;
    widget(v);
    if (ImGui::IsItemActive()) {
        draft.active = true;
        draft.value = v;
    }
    const bool commit = ImGui::IsItemDeactivatedAfterEdit();
    if (commit)
        draft.value = v;
    if (!ImGui::IsItemActive())
        draft.active = false;
    return commit && v != current;
}

}  // namespace

bool slider_on_release(const char* label, SliderDraft& draft, double current, double min,
                       double max, const char* format, ImGuiSliderFlags flags) {
    return held_value(draft, current, [&](double& v) {
        ImGui::SliderScalar(label, ImGuiDataType_Double, &v, &min, &max, format, flags);
    });
}

bool slider_int_on_release(const char* label, SliderDraft& draft, int current, int min, int max) {
    return held_value(draft, current, [&](double& v) {
        int i = static_cast<int>(std::lround(v));
        ImGui::SliderInt(label, &i, min, max);
        v = i;
    });
}

bool input_on_release(const char* label, SliderDraft& draft, double current, const char* format) {
    return held_value(draft, current, [&](double& v) {
        ImGui::InputDouble(label, &v, 0.0, 0.0, format);
        if (!std::isfinite(v))
            v = current;
    });
}

int series_plot(const char* id, const std::vector<double>& values, int highlight, ImVec2 size) {
    ImGui::PushID(id);
    if (size.x <= 0)
        size.x = ImGui::GetContentRegionAvail().x;
    size.x = std::max(size.x, 16.0f);
    size.y = std::max(size.y, 16.0f);
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const ImVec2 p1(p0.x + size.x, p0.y + size.y);
    ImGui::InvisibleButton("plot", size);
    const bool hovered = ImGui::IsItemHovered();
    const bool clicked = ImGui::IsItemClicked(ImGuiMouseButton_Left);
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->AddRectFilled(p0, p1, ImGui::GetColorU32(ImGuiCol_FrameBg), 3.0f);

    int picked = -1;
    if (values.empty()) {
        draw->AddText(ImVec2(p0.x + 6, p0.y + 4), ImGui::GetColorU32(ImGuiCol_TextDisabled),
                      "no data");
        ImGui::PopID();
        return picked;
    }
    const auto [lo, hi] = finite_range(values);
    const double pad = 6.0;
    PlotFrame frame;
    frame.x0 = p0.x + pad;
    frame.x1 = p1.x - pad;
    frame.y0 = p0.y + pad;
    frame.y1 = p1.y - pad;
    frame.lo = lo;
    frame.hi = hi;
    frame.n = static_cast<int>(values.size());

    const ImU32 line = ImGui::GetColorU32(ImGuiCol_PlotLines);
    const ImU32 mark = ImGui::GetColorU32(ImGuiCol_PlotLinesHovered);
    std::vector<ImVec2> points;
    for (int i = 0; i < frame.n; ++i) {
        if (!std::isfinite(values[i])) {
            // A gap in the series breaks the line.
            if (points.size() > 1)
                draw->AddPolyline(points.data(), static_cast<int>(points.size()), line, 0, 1.5f);
            points.clear();
            continue;
        }
        points.emplace_back(static_cast<float>(frame.x(i)), static_cast<float>(frame.y(values[i])));
        draw->AddCircleFilled(points.back(), 2.0f, line);
    }
    if (points.size() > 1)
        draw->AddPolyline(points.data(), static_cast<int>(points.size()), line, 0, 1.5f);

    char text[64];
    if (highlight >= 0 && highlight < frame.n && std::isfinite(values[highlight])) {
        const ImVec2 c(static_cast<float>(frame.x(highlight)),
                       static_cast<float>(frame.y(values[highlight])));
        draw->AddCircle(c, 5.0f, mark, 0, 2.0f);
        std::snprintf(text, sizeof(text), "[%d] %.4g", highlight, values[highlight]);
        draw->AddText(ImVec2(p0.x + 6, p0.y + 4), mark, text);
    }
    if (hovered) {
        const int i = frame.nearest(ImGui::GetIO().MousePos.x);
        ImGui::SetTooltip("[%d] %.6g", i, values[i]);
        if (clicked)
            picked = i;
    }
    ImGui::PopID();
    return picked;
}

void histogram_plot(const char* label, const Histogram& h, ImVec2 size) {
    // The title is a line of its own above the bars (an overlay inside the plot was covered
    // by them), and an empty histogram keeps the same height (the layout does not move).
    if (h.counts.empty() || h.total() == 0) {
        ImGui::TextDisabled("%s: no data", label);
        ImGui::Dummy(size);
        ImGui::TextDisabled("-");
        return;
    }
    ImGui::Text("%s (%d)", label, h.total());
    ImGui::PushID(label);
    ImGui::PlotHistogram("##histogram", h.counts.data(), static_cast<int>(h.counts.size()), 0,
                         nullptr, 0.0f, h.max_count() * 1.1f, size);
    ImGui::PopID();
    // The range, and what fell outside it (only the counts that are not zero).
    std::string caption = format_number("%.3g", h.lo) + " .. " + format_number("%.3g", h.hi);
    const std::pair<const char*, int> outside[] = {
        {"below", h.below}, {"above", h.above}, {"not finite", h.skipped}};
    for (const auto& [what, count] : outside) {
        if (count > 0)
            caption += ", " + std::to_string(count) + " " + what;
    }
    ImGui::TextDisabled("%s", caption.c_str());
}

void item_tooltip(const char* text) {
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s", text);
}

void same_line_if_fits(float width) {
    const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    const float next = ImGui::GetItemRectMax().x + ImGui::GetStyle().ItemSpacing.x;
    if (next + width <= right)
        ImGui::SameLine();
}

float small_button_width(const char* label) {
    return ImGui::CalcTextSize(label, nullptr, true).x + 2.0f * ImGui::GetStyle().FramePadding.x;
}

float radio_button_width(const char* label) {
    return ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x +
           ImGui::CalcTextSize(label, nullptr, true).x;
}

void tool_selector(ToolState& tools) {
    struct Choice {
        const char* label;
        Tool tool;
    };
    static const Choice choices[] = {
        {"Select", Tool::Select},
        {"ROI brush", Tool::RoiBrush},
        {"Function brush", Tool::FunctionBrush},
    };
    for (const Choice& c : choices) {
        if (&c != choices)
            same_line_if_fits(radio_button_width(c.label));
        if (ImGui::RadioButton(c.label, tools.tool == c.tool))
            tools.tool = c.tool;
    }
}

void brush_radius_settings(BrushSettings& brush) {
    ImGui::Checkbox("Geodesic radius", &brush.geodesic);
    if (brush.geodesic) {
        const double lo = 0.002, hi = 0.5;
        ImGui::SliderScalar("Radius", ImGuiDataType_Double, &brush.radius_geodesic, &lo, &hi,
                            "%.3f", ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
        item_tooltip("Along the surface, in units of the bounding-box diagonal");
    } else {
        ImGui::SliderFloat("Radius", &brush.radius_pixels, 2.0f, 200.0f, "%.0f px",
                           ImGuiSliderFlags_AlwaysClamp);
        item_tooltip("On the screen, in pixels");
    }
}

}  // namespace lapedit::ui
