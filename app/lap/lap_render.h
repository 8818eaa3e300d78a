#pragma once

//! \file `lap ... -output_image file.png`: renders the result of the steps headlessly (EGL
//! surfaceless, no display server) with the seed's display flags: -membraneColor, the
//! (interpolated) -input_function through the three-channel or -drawReds colormap, -curvature,
//! -textureMapping / -parameterize uvs, else the shaded surface. The input function's range is
//! the min/max of its finite values; the curvature's is its 2%..98% quantile range.

#include "app/lap/lap_options.h"
#include "app/lap/lap_steps.h"

namespace lapedit::lap {

//! Size of the image when -image_size is not given.
inline constexpr int kDefaultImageWidth = 800;
inline constexpr int kDefaultImageHeight = 600;

//! What the image shows, decided from the options and the run (GL-free, for tests).
enum class ImageContent { Shaded, MembraneColors, Function, Curvature, Texture, Checkerboard };

//! True when this build has the render engine (LAPEDIT_BUILD_GUI=ON).
bool image_rendering_available();

//! Refuses -output_image when this build has no render engine, or the file is not a .png.
//! \throw InvalidInputException naming -output_image and the reason.
void check_image_options(const LapOptions& options);

//! The content the options and the state of `run` ask for, in this order: -membraneColor,
//! the input function, -curvature, the -textureMapping image, a checkerboard through the
//! -parameterize uvs, else the shaded surface.
ImageContent image_content(const BatchRun& run);

//! The field range shown for `values`: min and max of the finite entries (a constant field
//! gets a range of width 1 around its value; no finite entry gives [0, 1]).
std::pair<double, double> finite_range(const VectorXd& values);

//! A robust range for `values`: the `fraction` and 1 - `fraction` quantiles of the finite
//! entries (nearest rank), so a few outliers (curvature spikes at creases) do not take the whole
//! colormap; falls back to finite_range when they coincide.
std::pair<double, double> quantile_range(const VectorXd& values, double fraction);

//! Renders run.mesh as image_content(run) says, fitted to the mesh, and queues the PNG in
//! run.writes (written only if every step succeeded).
//! \throw InvalidInputException if the build has no render engine; RenderException if no
//! headless context can be made; IOException naming the -textureMapping image if it cannot be
//! read.
void render_image_step(BatchRun& run);

}  // namespace lapedit::lap
