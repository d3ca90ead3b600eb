#pragma once
// A robot-centric 2D grid with named float32 layers (in the spirit of grid_map's core).
//
// Every layer is a row-major float matrix of rows x cols (see grid_math.hpp for the index
// convention); NaN means unknown. The map moves with the robot on a fixed world lattice: `move_to`
// shifts a circular buffer, so the data of cells that stay inside the map are not copied and only
// the newly exposed cells are cleared to NaN. Logical access (`at`, `set`) works at any time;
// `layer()` hands out a contiguous matrix in logical order, which rotates the buffers back into
// logical order first if the map has moved (done once per move, for all layers together).

#include <Eigen/Core>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "hybridtrav/grid_math.hpp"

namespace hybridtrav {

using LayerMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class GridMap {
public:
    /// A map of `length` metres (x, y) at `resolution` metres per cell, centred as close as the
    /// lattice allows to `center`. Throws std::invalid_argument on bad geometry (see make_geometry).
    GridMap(const Eigen::Vector2d& length, double resolution, const Eigen::Vector2d& center);

    const GridGeometry& geometry() const { return geometry_; }
    double resolution() const { return geometry_.resolution; }
    int rows() const { return geometry_.rows; }
    int cols() const { return geometry_.cols; }
    Eigen::Vector2d length() const { return geometry_.length(); }
    Eigen::Vector2d center() const { return geometry_.center(); }

    /// Add a layer filled with `fill` (NaN: unknown). Throws std::invalid_argument for an empty or
    /// duplicate name.
    void add_layer(const std::string& name, float fill = std::numeric_limits<float>::quiet_NaN());
    /// Add a layer whose values are unspecified until the caller writes them: for a computation
    /// that writes every cell of its output layer anyway (the fill of `add_layer` is then a wasted
    /// pass over the layer, e.g. ten 640 kB layers a frame for the risk layers). The same errors
    /// as `add_layer`; returns the new layer's storage (buffer order, as `raw_data`).
    float* add_layer_for_overwrite(const std::string& name);
    /// Remove a layer; throws std::out_of_range when it does not exist.
    void remove_layer(const std::string& name);
    bool has_layer(const std::string& name) const { return layers_.count(name) != 0; }
    /// Layer names in the order they were added.
    const std::vector<std::string>& layer_names() const { return layer_order_; }

    /// The layer as a contiguous matrix in logical order (see the header comment). Throws
    /// std::out_of_range naming the missing layer. The reference stays valid until the layer is
    /// removed; its contents are re-ordered by the next call after a move.
    LayerMatrix& layer(const std::string& name);
    /// Read-only logical view; requires that no move is pending (call `normalize()` after a move).
    const LayerMatrix& layer(const std::string& name) const;

    /// Value of a cell by logical index, whatever the buffer state. No bounds check beyond debug asserts.
    float at(const std::string& name, const CellIndex& index) const;
    void set(const std::string& name, const CellIndex& index, float value);
    /// Offset of a logical cell in the layers' flat storage (for hot loops over raw buffers).
    std::size_t storage_offset(const CellIndex& index) const;
    /// The layer's raw storage, in buffer order (use `storage_offset` to address it).
    float* raw_data(const std::string& name);
    const float* raw_data(const std::string& name) const;

    /// Move the map so that its centre is as close as the lattice allows to (x, y). Cells that stay
    /// inside keep their values bit for bit; newly exposed cells become NaN in every layer.
    /// Returns the shift applied, in cells (col shift along x, row shift along y).
    CellIndex move_to(const Eigen::Vector2d& position);

    /// True when the buffers are in logical order (no move since the last normalization).
    bool is_normalized() const { return start_.row == 0 && start_.col == 0; }
    /// Rotate all layers into logical order (cheap no-op when already in order).
    void normalize();

    /// Set every cell of a layer to `value`.
    void fill(const std::string& name, float value);
    /// Set every cell of every layer to NaN.
    void clear_all();

private:
    LayerMatrix& find_layer(const std::string& name);
    const LayerMatrix& find_layer(const std::string& name) const;
    void clear_rows(int first_logical_row, int count);
    void clear_cols(int first_logical_col, int count);

    GridGeometry geometry_;
    CellIndex start_;  ///< buffer position of logical cell (0, 0)
    std::unordered_map<std::string, LayerMatrix> layers_;
    std::vector<std::string> layer_order_;
};

}  // namespace hybridtrav
