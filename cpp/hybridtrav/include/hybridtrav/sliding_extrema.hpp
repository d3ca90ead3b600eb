#pragma once
// Sliding-window maximum and minimum over a 2-D float grid in O(1) per cell, whatever the window.
//
// The van Herk / Gil-Werman algorithm: split each line into blocks of the window length w, keep a
// running maximum from the left edge of every block and one from its right edge; the maximum of
// any w-long window is then the larger of one suffix and one prefix value (3 comparisons per
// cell). A square window is separable: first along rows, then along columns. The column pass works
// on whole rows at a time so that memory is read contiguously.
//
// Non-finite inputs (NaN = unknown) are ignored; a window with no finite value yields NaN. Windows
// are clipped at the grid edge (cells outside the grid count as unknown).

#include "hybridtrav/grid_map.hpp"

namespace hybridtrav {

/// out(r, c) = max of the finite values of `in` within rows [r - half, r + half] and cols
/// [c - half, c + half]; NaN when none. Throws std::invalid_argument for half < 0.
void sliding_max(const LayerMatrix& in, int half, LayerMatrix& out);

/// As `sliding_max`, with the minimum.
void sliding_min(const LayerMatrix& in, int half, LayerMatrix& out);

/// out = sliding max - sliding min over the finite values (NaN where none), in one pass over the
/// input: the step filter's first window.
void sliding_range(const LayerMatrix& in, int half, LayerMatrix& out);

}  // namespace hybridtrav
