#pragma once
// A z-buffer at mask resolution: the nearest depth (camera z, metres) of the map's surface per pixel.
//
// The semantic projector renders every cell it can see as a box (its top at the cell's elevation, its
// sides down to its lowest neighbour) by splatting the box's projected bounding rectangle with the
// box's nearest depth. A cell is then occluded when its own point lies clearly behind what the buffer
// holds at its pixel. Pixels follow the camera convention (centre of pixel (i, j) at u = i, v = j).

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace hybridtrav {

class DepthBuffer {
public:
    DepthBuffer(int width, int height)
        : width_(width), height_(height),
          depth_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), kEmpty) {}

    static constexpr float kEmpty = std::numeric_limits<float>::infinity();

    int width() const { return width_; }
    int height() const { return height_; }
    void clear() { std::fill(depth_.begin(), depth_.end(), kEmpty); }
    float at(int pixel) const { return depth_[static_cast<std::size_t>(pixel)]; }
    const std::vector<float>& data() const { return depth_; }

    /// Lower to `depth` every pixel whose centre lies in [u_min, u_max] x [v_min, v_max] (clipped to
    /// the image), and always the pixel `own_pixel`, so a box smaller than a pixel still covers the
    /// pixel its own point falls in.
    void splat(double u_min, double u_max, double v_min, double v_max, float depth, int own_pixel) {
        lower(static_cast<std::size_t>(own_pixel), depth);
        const int i0 = std::max(0, static_cast<int>(std::ceil(std::max(u_min, -1.0))));
        const int i1 = std::min(width_ - 1, static_cast<int>(std::floor(std::min(u_max, double(width_)))));
        const int j0 = std::max(0, static_cast<int>(std::ceil(std::max(v_min, -1.0))));
        const int j1 = std::min(height_ - 1, static_cast<int>(std::floor(std::min(v_max, double(height_)))));
        for (int j = j0; j <= j1; ++j) {
            float* row = depth_.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(width_);
            for (int i = i0; i <= i1; ++i) row[i] = std::min(row[i], depth);
        }
    }

private:
    void lower(std::size_t pixel, float depth) { depth_[pixel] = std::min(depth_[pixel], depth); }

    int width_;
    int height_;
    std::vector<float> depth_;
};

}  // namespace hybridtrav
