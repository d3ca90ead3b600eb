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
//
// What is formed only when it is read: the mapped count of a non-lethal class (the CVaR's tail walks
// the classes from the most expensive and stops when its mass is full, mostly after a few) is formed
// for the batch when a cell of it first reads that class; the non-lethal sums only when the class
// model reads them. (Prefetching the next batch's count layers was tried: no measurable change.)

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
    /// with confusion: sum_j counts_j M[j][k] of the s-th class of safe_order() at s * kSeenBatch + c,
    /// for s < mapped_ready (seen_mapped_counts forms the others)
    std::vector<float> mapped;
    std::size_t mapped_ready = 0;
    std::ptrdiff_t cells = 0;   ///< cells in the batch
    float total[kSeenBatch] = {};  ///< sum of the cell's counts, in class order
    /// with confusion: the sums confused_moments_from_sums reads (the non-lethal two only if it reads them)
    float sums[kConfusionSums][kSeenBatch] = {};
};

/// Reads cells [start, start + n) (n <= kSeenBatch) of the count layers `counts` (nullptr: the
/// class has no layer, count 0); with `confused`, the confusion sums too.
void load_seen_cells(const RiskClassModel& classes, const std::vector<const float*>& counts, std::ptrdiff_t start,
                     std::ptrdiff_t n, bool confused, SeenCellBatch& batch);

/// Forms the batch's mapped counts of the classes mapped_ready..s of classes.safe_order().
void form_seen_mapped_counts(const RiskClassModel& classes, SeenCellBatch& batch, std::size_t s);

/// The batch's mapped counts of the s-th class of classes.safe_order() (the batch's cells), formed
/// on the first call for s. (Inline: the CVaR walk asks for one class of one cell at a time.)
inline const float* seen_mapped_counts(const RiskClassModel& classes, SeenCellBatch& batch, std::size_t s) {
    if (s >= batch.mapped_ready) form_seen_mapped_counts(classes, batch, s);
    return batch.mapped.data() + s * kSeenBatch;
}

}  // namespace hybridtrav::detail
