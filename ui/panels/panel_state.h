#pragma once

//! \file What the panels remember between frames (part of UiState): inputs that become
//! commands when a button is pressed.

namespace lapedit::ui {

struct PanelState {
    int dijkstra_center = -1;
    double dijkstra_radius = 0.1;  //!< in units of the bounding-box diagonal
    int membrane_count = 100;
    int membrane_seed = 1;
    int parameterize_method = 0;    //!< 0 seed, 1 harmonic, 2 lscm
    int parameterize_boundary = 0;  //!< 0 square, 1 circle
    int histogram_bins = 30;
};

}  // namespace lapedit::ui
