#pragma once
// Summed-area tables (integral images) over a rows x cols grid, for box sums in O(1) per query.
//
// The table stores, at (r + 1, c + 1), the sum of all values in rows [0, r] and cols [0, c]; the
// extra zero row and column remove the edge cases from every query. `T` is any value type with
// `+=`, `+` and `-` (a double, or a struct of moments), so one table can carry several running sums
// side by side: the four corner reads of a query then touch adjacent memory.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace hybridtrav {

template <typename T>
class SummedAreaTable {
public:
    SummedAreaTable() = default;

    /// Build from `value(row, col)` over a rows x cols grid.
    template <typename ValueAt>
    void build(int rows, int cols, ValueAt&& value) {
        rows_ = rows;
        cols_ = cols;
        stride_ = static_cast<std::size_t>(cols) + 1;
        table_.assign((static_cast<std::size_t>(rows) + 1) * stride_, T{});
        for (int r = 0; r < rows; ++r) {
            T running{};  // sum of this row up to the current column
            const std::size_t above = static_cast<std::size_t>(r) * stride_;
            const std::size_t here = above + stride_;
            for (int c = 0; c < cols; ++c) {
                running += value(r, c);
                table_[here + c + 1] = table_[above + c + 1] + running;
            }
        }
    }

    int rows() const { return rows_; }
    int cols() const { return cols_; }

    /// Sum over rows [r0, r1] and cols [c0, c1] (inclusive), clipped to the grid; empty -> T{}.
    T box_sum(int r0, int c0, int r1, int c1) const {
        r0 = std::max(r0, 0);
        c0 = std::max(c0, 0);
        r1 = std::min(r1, rows_ - 1);
        c1 = std::min(c1, cols_ - 1);
        if (r0 > r1 || c0 > c1) return T{};
        const std::size_t top = static_cast<std::size_t>(r0) * stride_;
        const std::size_t bottom = (static_cast<std::size_t>(r1) + 1) * stride_;
        return table_[bottom + c1 + 1] - table_[bottom + c0] - table_[top + c1 + 1] + table_[top + c0];
    }

    /// Sum over the square of half-width `half` centred on (row, col), clipped to the grid.
    T centered_sum(int row, int col, int half) const { return box_sum(row - half, col - half, row + half, col + half); }

private:
    int rows_ = 0;
    int cols_ = 0;
    std::size_t stride_ = 1;
    std::vector<T> table_;
};

}  // namespace hybridtrav
