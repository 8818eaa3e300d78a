#pragma once

//! \file Small helpers of the panels: histograms and series plots (pure binning and layout
//! maths, tested without a window, plus the ImGui widgets drawing them), sliders that commit
//! once, on release, so a drag does not flood the session with commands, and the tool and
//! brush controls two panels share.

#include <vector>

#include <imgui.h>

#include "engine/geometry/param/distortion.h"
#include "ui/panels/panel_state.h"
#include "ui/tools/tool_state.h"

namespace lapedit::ui {

//! Bins `values` into `bins` (>= 1) equal bins over [lo, hi] (lo < hi); bin k holds
//! [lo + k w, lo + (k+1) w), the last one also hi.
Histogram histogram(const VectorXd& values, int bins, double lo, double hi);

//! Angle distortion σ1/σ2 of the report's faces over [1, p99] (at least [1, 1.01], so a
//! conformal map shows as one full first bin). Degenerate faces (±inf, NaN) are skipped.
Histogram angle_distortion_histogram(const DistortionReport& report, int bins);

//! log2 of the area distortion over [-L, L], L = log2 of the p99 of max(r, 1/r) (at least
//! 0.01): 0 where a face keeps its share of the area, ±1 where it doubles or halves it.
Histogram area_distortion_histogram(const DistortionReport& report, int bins);

//! Brings `cache` up to date with the field `values` shown with `settings` (nothing to do when
//! neither changed); returns true if it recomputed. A null field leaves it untouched.
bool update_field_range(FieldRangeCache& cache, const std::shared_ptr<const VectorXd>& values,
                        const FieldSettings& settings);

//! The same for the distortion histograms of `report` at `bins` bins.
bool update_distortion_histograms(DistortionHistograms& cache,
                                  const std::shared_ptr<const DistortionReport>& report, int bins);

//! Layout of a series plot: sample i of n at x, value v at y (screen y grows downwards) in the
//! rectangle [x0, x1] by [y0, y1] over the value range [lo, hi].
struct PlotFrame {
    double x0 = 0, y0 = 0, x1 = 1, y1 = 1;
    double lo = 0, hi = 1;
    int n = 1;
    double x(int i) const;
    double y(double v) const;
    //! The sample whose x is nearest to `px` (clamped to [0, n-1]).
    int nearest(double px) const;
};

//! [min, max] of the finite values (a constant series gets a range of width 1 around it; an
//! empty one [0, 1]).
std::pair<double, double> finite_range(const std::vector<double>& values);

//! log10 of each value, or NaN where it is not positive (ARAP energies plotted on a log axis).
std::vector<double> log10_values(const std::vector<double>& values);

//! A slider over a document value `current`: shows the document's value unless held, the held
//! value while dragged, and returns true once, on release after an edit, with the value in
//! draft.value (never while the drag goes on).
bool slider_on_release(const char* label, SliderDraft& draft, double current, double min,
                       double max, const char* format = "%.3f", ImGuiSliderFlags flags = 0);
//! The same over an integer value.
bool slider_int_on_release(const char* label, SliderDraft& draft, int current, int min, int max);
//! A typed number over a document value, committed when the field loses focus or on Enter.
bool input_on_release(const char* label, SliderDraft& draft, double current,
                      const char* format = "%.6g");

//! A series (e.g. the eigenvalue spectrum) as a polyline with a dot per sample; sample
//! `highlight` is ringed and labelled. Returns the sample clicked this frame, or -1.
int series_plot(const char* id, const std::vector<double>& values, int highlight, ImVec2 size);

//! A histogram: its title and count on a line above the bars, its range under them (and what
//! fell outside it). Without data the same height stays reserved.
void histogram_plot(const char* label, const Histogram& histogram, ImVec2 size);

//! A tooltip on the last item while it is hovered.
void item_tooltip(const char* text);

//! ImGui::SameLine() when an item `width` wide still fits right of the last one, else nothing
//! (it starts the next line): a row of buttons wraps at a narrow panel instead of running past
//! its edge.
void same_line_if_fits(float width);
//! The width of ImGui::SmallButton(label) and of ImGui::RadioButton(label, ...).
float small_button_width(const char* label);
float radio_button_width(const char* label);

//! Radio buttons choosing the viewport tool: Select, ROI brush, Function brush.
void tool_selector(ToolState& tools);
//! A brush's radius: on the screen (pixels) or along the surface (units of the bounding-box
//! diagonal).
void brush_radius_settings(BrushSettings& brush);

}  // namespace lapedit::ui
