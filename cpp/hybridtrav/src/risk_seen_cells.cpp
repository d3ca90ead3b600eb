// Batched reading of the seen cells' class counts (see risk_seen_cells.hpp).
#include "risk_seen_cells.hpp"

#include <algorithm>

#include "vector_clones.hpp"

namespace hybridtrav::detail {

HYBRIDTRAV_VECTOR_CLONES void load_seen_cells(const RiskClassModel& classes, const std::vector<const float*>& counts,
                                              std::ptrdiff_t start, std::ptrdiff_t n, bool confused, SeenCellBatch& batch) {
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
    for (std::size_t i = 0; i < kConfusionSums; ++i) {
        float* __restrict sums = batch.sums[i];
        std::fill(sums, sums + n, 0.0f);
        for (std::size_t j = 0; j < counts.size(); ++j) {
            const float property = classes.mapped_properties(j)[i];
            const float* __restrict p = batch.counts.data() + j * kSeenBatch;
            for (std::ptrdiff_t c = 0; c < n; ++c) sums[c] += p[c] * property;
        }
    }
    const std::vector<std::size_t>& safe = classes.safe_order();
    for (std::size_t s = 0; s < safe.size(); ++s) {
        const float* column = classes.confusion_column(safe[s]);
        float* __restrict mapped = batch.mapped.data() + s * kSeenBatch;
        std::fill(mapped, mapped + n, 0.0f);
        for (std::size_t j = 0; j < counts.size(); ++j) {
            const float m = column[j];
            const float* __restrict p = batch.counts.data() + j * kSeenBatch;
            for (std::ptrdiff_t c = 0; c < n; ++c) mapped[c] += p[c] * m;
        }
    }
}

}  // namespace hybridtrav::detail
