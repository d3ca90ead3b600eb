#pragma once
// The class counts of a run of seen cells, read in a batch (private to risk_fusion.cpp).
//
// Cell by cell, a seen cell's counts are one load from each of the K count layers, summed one after
// the other, and the confusion's sums add K rows of properties: chains of dependent float additions,
// which left most of the cell's time waiting on them. A batch of consecutive cells (a row of the
// camera's wedge) takes the classes outer and the cells inner: each count layer is read as a
// contiguous run, and the cells' chains run side by side in the vector unit. The float operations
// and their order per cell are the cell loop's (a count of 0, which the cell loop skips, adds exactly
// +0 to sums that are never -0), so the results are the same bit for bit.

#include <cstddef>
#include <vector>

#include "risk_class_model.hpp"

namespace hybridtrav::detail {

/// Cells per batch: the batch's arrays stay in L1.
inline constexpr std::ptrdiff_t kSeenBatch = 64;

struct SeenCellBatch {
    SeenCellBatch(std::size_t classes, std::size_t safe_classes)
        : counts(classes * kSeenBatch), mapped(safe_classes * kSeenBatch) {}
    std::vector<float> counts;  ///< class k of cell c at k * kSeenBatch + c (unknown read as 0)
    /// with confusion: sum_j counts_j M[j][k] of the s-th class of safe_order() at s * kSeenBatch + c
    /// (the CVaR's tail reads them through confused_probability_of)
    std::vector<float> mapped;
    float total[kSeenBatch];    ///< sum of the cell's counts, in class order
    float sums[kConfusionSums][kSeenBatch];  ///< with confusion: the sums confused_moments_from_sums reads
};

/// Reads cells [start, start + n) (n <= kSeenBatch) of the count layers `counts` (nullptr: the
/// class has no layer, count 0); with `confused`, the confusion sums and mapped counts too.
void load_seen_cells(const RiskClassModel& classes, const std::vector<const float*>& counts, std::ptrdiff_t start,
                     std::ptrdiff_t n, bool confused, SeenCellBatch& batch);

}  // namespace hybridtrav::detail
