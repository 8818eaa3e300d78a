#pragma once

//! \file What the panels remember between frames (part of UiState): inputs that become
//! commands when a button is pressed, and the values of sliders being dragged.

namespace lapedit::ui {

//! A slider (or typed field) over a document value while it is held: the value shown during
//! the drag, committed as one command on release. Inactive, the widget shows the document.
struct SliderDraft {
    bool active = false;
    double value = 0;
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

    int parameterize_method = 0;    //!< 0 seed, 1 harmonic, 2 lscm
    int parameterize_boundary = 0;  //!< harmonic: 0 square, 1 circle
    int parameterize_vertex = -1;   //!< the cut's vertex; -1: the selected vertex (or 0)
    int histogram_bins = 30;

    //! Sliders over document values (see SliderDraft).
    SliderDraft anchor_weight, iterations, eigen_index, percentile, range_min, range_max;
};

}  // namespace lapedit::ui
