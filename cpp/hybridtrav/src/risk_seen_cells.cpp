// Batched reading of the seen cells' class counts (see risk_seen_cells.hpp).
#include "risk_seen_cells.hpp"

#include <algorithm>

#include "vector_clones.hpp"

namespace hybridtrav::detail {

HYBRIDTRAV_VECTOR_CLONES void load_seen_cells(const RiskClassModel& classes, const std::vector<const float*>& counts,
                                              std::ptrdiff_t start, std::ptrdiff_t n, bool confused, SeenCellBatch& batch) {
    batch.cells = n;
    batch.mapped_ready = 0;
    float* __restrict total = batch.total;
    std::fill(total, total + n, 0.0f);
    for (std::size_t k = 0; k < counts.size(); ++k) {
        float* __restrict p = batch.counts.data() + k * kSeenBatch;
        if (counts[k] == nullptr) {
            std::fill(p, p + n, 0.0f);
        } else {
            const float* __restrict v = counts[k] + start;
            for (std::ptrdiff_t c = 0; c < n; ++c) p[c] = v[c] == v[c] ? v[c] : 0.0f;
        }
        for (std::ptrdiff_t c = 0; c < n; ++c) total[c] += p[c];
    }
    if (!confused) return;
    const std::size_t sums_read = classes.reads_safe_sums() ? kConfusionSums : 3;  // (lethal, t, t^2 always)
    for (std::size_t i = 0; i < sums_read; ++i) {
        float* __restrict sums = batch.sums[i];
        std::fill(sums, sums + n, 0.0f);
        for (std::size_t j = 0; j < counts.size(); ++j) {
            const float property = classes.mapped_properties(j)[i];
            const float* __restrict p = batch.counts.data() + j * kSeenBatch;
            for (std::ptrdiff_t c = 0; c < n; ++c) sums[c] += p[c] * property;
        }
    }
}

HYBRIDTRAV_VECTOR_CLONES void form_seen_mapped_counts(const RiskClassModel& classes, SeenCellBatch& batch, std::size_t s) {
    const std::size_t k_count = classes.classes();
    const std::ptrdiff_t n = batch.cells;
    for (; batch.mapped_ready <= s; ++batch.mapped_ready) {
        const float* column = classes.confusion_column(classes.safe_order()[batch.mapped_ready]);
        float* __restrict mapped = batch.mapped.data() + batch.mapped_ready * kSeenBatch;
        std::fill(mapped, mapped + n, 0.0f);
        for (std::size_t j = 0; j < k_count; ++j) {
            const float m = column[j];
            const float* __restrict p = batch.counts.data() + j * kSeenBatch;
            for (std::ptrdiff_t c = 0; c < n; ++c) mapped[c] += p[c] * m;
        }
    }
}

}  // namespace hybridtrav::detail
