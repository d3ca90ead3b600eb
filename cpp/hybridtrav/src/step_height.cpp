// Step height with the second-window correction (see step_height.hpp).
#include "hybridtrav/step_height.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "hybridtrav/sliding_extrema.hpp"
#include "hybridtrav/summed_area.hpp"

namespace hybridtrav {

namespace {

void require_windows(const StepWindows& windows) {
    if (windows.first_half < 0 || windows.second_half < 0) {
        throw std::invalid_argument("step window half-widths must be >= 0");
    }
    if (!(windows.count_height > 0)) {
        throw std::invalid_argument("step count height must be > 0, got " + std::to_string(windows.count_height));
    }
    if (windows.critical_cells < 1) {
        throw std::invalid_argument("step critical cell number must be >= 1, got " +
                                    std::to_string(windows.critical_cells));
    }
}

/// The step of every cell from its first-window range `difference` (set to NaN where the
/// elevation is unknown) and the second window's support count.
void step_from_range(const LayerMatrix& elevation, const StepWindows& windows, LayerMatrix& difference,
                     LayerMatrix& step) {
    const int rows = static_cast<int>(elevation.rows());
    const int cols = static_cast<int>(elevation.cols());
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (Eigen::Index i = 0; i < elevation.size(); ++i) {
        if (!std::isfinite(elevation.data()[i])) difference.data()[i] = nan;  // unknown cells stay unknown
    }
    const float tau = static_cast<float>(windows.count_height);
    SummedAreaTable<int> above;
    above.build(rows, cols, [&](int r, int c) { return difference(r, c) > tau ? 1 : 0; });
    step.resize(rows, cols);
    const float inverse_critical = 1.0f / static_cast<float>(windows.critical_cells);
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            if (!std::isfinite(elevation(r, c))) {
                step(r, c) = nan;
                continue;
            }
            // The cell's own wheel window, not the largest one around it (docs/lethal.md, rule 2):
            // the flat ground beside a step is not a step; the second window only counts support.
            const float own = difference(r, c);
            const float count = static_cast<float>(above.centered_sum(r, c, windows.second_half));
            const float supported = own * std::min(1.0f, count * inverse_critical);
            step(r, c) = std::max(std::min(own, tau), supported);
        }
    }
}

}  // namespace

void compute_step_height(const LayerMatrix& elevation, const StepWindows& windows, LayerMatrix& step) {
    require_windows(windows);
    LayerMatrix difference;
    sliding_range(elevation, windows.first_half, difference);
    step_from_range(elevation, windows, difference, step);
}

void compute_step_height(const LayerMatrix& elevation, const LayerMatrix& centre_height, const StepWindows& windows,
                         LayerMatrix& step) {
    require_windows(windows);
    if (centre_height.rows() != elevation.rows() || centre_height.cols() != elevation.cols()) {
        throw std::invalid_argument("centre_height must have the elevation's shape (" +
                                    std::to_string(elevation.rows()) + " x " + std::to_string(elevation.cols()) +
                                    "), got " + std::to_string(centre_height.rows()) + " x " +
                                    std::to_string(centre_height.cols()));
    }
    LayerMatrix centre(elevation.rows(), elevation.cols());
    for (Eigen::Index i = 0; i < elevation.size(); ++i) {
        centre.data()[i] = centre_step_height(elevation.data()[i], centre_height.data()[i]);
    }
    LayerMatrix difference, centre_difference;
    sliding_range(elevation, windows.first_half, difference);
    sliding_range(centre, windows.first_half, centre_difference);
    for (Eigen::Index i = 0; i < difference.size(); ++i) {
        difference.data()[i] = wheel_window_step(difference.data()[i], centre_difference.data()[i]);
    }
    step_from_range(elevation, windows, difference, step);
}

}  // namespace hybridtrav
