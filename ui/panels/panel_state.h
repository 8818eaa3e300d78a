#pragma once

//! \file What the panels remember between frames (part of UiState): inputs that become
//! commands when a button is pressed, the values of sliders being dragged, and figures derived
//! from the document's arrays (recomputed only when an array changes: a percentile range sorts
//! every value, a histogram visits every face, neither belongs in every frame).

#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "engine/edit/deform_options.h"
#include "engine/edit/document.h"
#include "engine/geometry/param/parameterization.h"

namespace lapedit::ui {

//! A slider (or typed field) over a document value while it is held: the value shown during
//! the drag, committed as one command on release. Inactive, the widget shows the document.
struct SliderDraft {
    bool active = false;
    double value = 0;
};

//! Counts of values in equal bins over [lo, hi].
struct Histogram {
    double lo = 0, hi = 1;
    std::vector<float> counts;  //!< #bins (float: what ImGui::PlotHistogram takes)
    int below = 0, above = 0;   //!< finite values outside [lo, hi]
    int skipped = 0;            //!< values that are not finite
    float max_count() const;
    int total() const;  //!< values counted in the bins
};

//! The shown field's range: what the colormap spans (field_range) and the finite values' extent.
struct FieldRangeCache {
    std::weak_ptr<const VectorXd> values;  //!< the field it was computed from
    RangeMode mode = RangeMode::Auto;      //!< and its range settings
    double percentile = 0, min = 0, max = 0;
    std::pair<double, double> shown{0.0, 1.0};
    double lo = 0, hi = 0;  //!< of the finite values
    int finite = 0;         //!< how many values are finite
};

//! Angle and log2 area distortion histograms of one DistortionReport at one bin count.
struct DistortionHistograms {
    std::weak_ptr<const DistortionReport> report;
    int bins = 0;
    Histogram angle, area;
};

struct PanelState {
    //! Dijkstra ROI: the centre vertex (-1: the selected vertex) and the geodesic radius.
    int dijkstra_center = -1;
    double dijkstra_radius = 0.1;  //!< in units of the bounding-box diagonal

    //! Membrane over `membrane_count` random vertices (when there is no anchor), or over the
    //! geodesic disk of `membrane_radius` around the selected vertex.
    int membrane_count = 100;
    int membrane_seed = 1;
    bool membrane_region = false;
    double membrane_radius = 0.1;  //!< in units of the bounding-box diagonal

    ParameterizationMethod parameterize_method = ParameterizationMethod::SquareCut;
    BoundaryShape parameterize_boundary = BoundaryShape::Square;  //!< harmonic maps
    int parameterize_vertex = -1;  //!< the cut's vertex; -1: the selected vertex (or 0)
    int histogram_bins = 30;

    //! Sliders over document values (see SliderDraft).
    SliderDraft eigen_index, percentile, range_min, range_max;
    //! The deformation options' sliders (option_controls), by option.
    std::map<DeformOptionId, SliderDraft> option_drafts;

    double last_factor_ms = 0;  //!< the last factorization that took time (0 = reused)
    FieldRangeCache field_range;
    DistortionHistograms distortion_histograms;
};

}  // namespace lapedit::ui
