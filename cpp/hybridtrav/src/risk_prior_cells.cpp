// Batched risk of the cells priced by a prior alone (see risk_prior_cells.hpp).
#include "risk_prior_cells.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "small_table_lookup.hpp"
#include "vector_clones.hpp"

namespace hybridtrav::detail {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr std::ptrdiff_t kBlock = 256;  // cells per batch: the per-cell scratch stays in L1
constexpr std::ptrdiff_t kShortRun = 16;  // runs of fewer cells on average: gathered by bin instead

// x - x is 0 exactly for finite x: a quiet isfinite that the vectoriser accepts.
inline bool finite(float x) { return x - x == 0.0f; }

// One block's values under one prior model, before they are written.
struct BlockValues {
    float scale[kBlock], lethal[kBlock], geo[kBlock], taken[kBlock], tail_cost[kBlock], mean_cost[kBlock],
        known_flag[kBlock], risk_value[kBlock];
};

// The inputs of `count` cells (contiguous: a block, or a block's cells of one slope bin gathered).
struct CellInputs {
    const float* p_geo;
    const float* safe;
    const float* elevation;
};

// A block's prior values: one model's for every cell (OneModel), or each cell's own bin's (PerCell).
struct OneModel {
    const PriorCellModel& m;
    float lethal_mass(std::ptrdiff_t) const { return m.lethal_mass; }
    float class_part(std::ptrdiff_t) const { return m.semantic_weight * m.safe_cost_sum; }
    float safe_mass(std::ptrdiff_t) const { return m.safe_mass; }
    float atom_mass(std::size_t k, std::ptrdiff_t) const { return m.atom_mass[k]; }
};

// The prior models' values looked up per cell by its slope bin (small_table_lookup.hpp).
struct PerCellValues {
    float lethal_mass[kBlock], class_part[kBlock], safe_mass[kBlock], mean[kBlock], std_dev[kBlock];
    std::vector<float> atom_mass;  // atoms x kBlock
};
struct PerCell {
    const PerCellValues& v;
    float lethal_mass(std::ptrdiff_t c) const { return v.lethal_mass[c]; }
    float class_part(std::ptrdiff_t c) const { return v.class_part[c]; }
    float safe_mass(std::ptrdiff_t c) const { return v.safe_mass[c]; }
    float atom_mass(std::size_t k, std::ptrdiff_t c) const { return v.atom_mass[k * kBlock + static_cast<std::size_t>(c)]; }
};

// (always inlined into each clone below, so that it is compiled for the clone's target)
template <class Prior>
inline __attribute__((always_inline)) void block_values_of(const PriorCellModel& m, const Prior& prior, std::ptrdiff_t count,
                                                           const CellInputs in, BlockValues& v) {
    const float a = m.semantic_weight, b = 1.0f - a, tail = m.tail;
    const float* pg = in.p_geo;
    const float* gs = in.safe;
    for (std::ptrdiff_t c = 0; c < count; ++c) {
        const float g = finite(gs[c]) ? gs[c] : 0.0f;  // only non-finite when pg == 1
        v.scale[c] = 1.0f - pg[c];
        v.lethal[c] = pg[c] + v.scale[c] * prior.lethal_mass(c);
        v.geo[c] = b * g;
        v.taken[c] = std::min(v.lethal[c], tail);
        v.tail_cost[c] = v.taken[c];
    }
    for (std::size_t k = 0; k < m.atom_mass.size(); ++k) {  // the tail, most expensive atoms first
        const float cost = m.atom_cost[k];  // (the same for every prior: a * t_k)
        int open = 0;  // cells whose tail is not yet full: when none is, the other atoms add exactly 0
        for (std::ptrdiff_t c = 0; c < count; ++c) {
            const float t = std::min(v.scale[c] * prior.atom_mass(k, c), tail - v.taken[c]);
            const float used = v.taken[c] < tail ? t : 0.0f;  // past the tail: adds exactly 0
            v.tail_cost[c] += used * (cost + v.geo[c]);
            v.taken[c] += used;
            open += v.taken[c] < tail ? 1 : 0;
        }
        if (open == 0) break;
    }
    // The outputs, at most two selects per loop: GCC does not vectorise loops with more.
    const float* z = in.elevation;
    for (std::ptrdiff_t c = 0; c < count; ++c) {
        const float g0 = finite(gs[c]) ? gs[c] : 0.0f;
        v.mean_cost[c] = v.lethal[c] + v.scale[c] * (prior.class_part(c) + b * g0 * prior.safe_mass(c));
    }
    for (std::ptrdiff_t c = 0; c < count; ++c) {
        // Unseen cells are unknown unless the geometry is (eq. 5's unknown stays unknown).
        const bool known = finite(z[c]) & finite(pg[c]) & ((pg[c] == 1.0f) | finite(gs[c]));
        v.known_flag[c] = known ? 1.0f : 0.0f;
    }
    for (std::ptrdiff_t c = 0; c < count; ++c) {
        v.risk_value[c] = std::min(v.tail_cost[c] / std::max(v.taken[c], 1e-12f), 1.0f);
    }
    for (std::ptrdiff_t c = 0; c < count; ++c) {
        v.lethal[c] = 1.0f - v.lethal[c];  // now P(traversable)
        v.mean_cost[c] = std::min(v.mean_cost[c], 1.0f);
    }
}

HYBRIDTRAV_VECTOR_CLONES void block_values(const PriorCellModel& m, std::ptrdiff_t count, const CellInputs in, BlockValues& v) {
    block_values_of(m, OneModel{m}, count, in, v);
}

HYBRIDTRAV_VECTOR_CLONES void block_values_per_cell(const PriorCellModel& shared, const PerCellValues& per_cell,
                                                    std::ptrdiff_t count, const CellInputs in, BlockValues& v) {
    block_values_of(shared, PerCell{per_cell}, count, in, v);
}

// The models' values as tables of kSmallTable floats, in PerCellValues' order (the 5 per-cell
// values, then the atoms), for small_table_lookup.
std::vector<float> model_tables(const std::vector<PriorCellModel>& models) {
    const std::size_t atoms = models[0].atom_mass.size();
    std::vector<float> tables((5 + atoms) * kSmallTable, 0.0f);
    for (std::size_t b = 0; b < models.size(); ++b) {
        const PriorCellModel& m = models[b];
        const float values[5] = {m.lethal_mass, m.semantic_weight * m.safe_cost_sum, m.safe_mass, m.mean, m.std_dev};
        for (std::size_t i = 0; i < 5; ++i) tables[i * kSmallTable + b] = values[i];
        for (std::size_t k = 0; k < atoms; ++k) tables[(5 + k) * kSmallTable + b] = m.atom_mass[k];
    }
    return tables;
}

// Each cell's values of its bin's model, one permute per 8 cells and value: where the bins break
// into short runs this replaces gathering each bin's cells, whose scattered loads and stores do
// not vectorise (still the way without AVX2, or with more than 8 priors). Copies: the same bits.
void look_up_per_cell(const std::vector<float>& tables, const std::int32_t* bin, std::ptrdiff_t count, PerCellValues& out) {
    float* const outputs[5] = {out.lethal_mass, out.class_part, out.safe_mass, out.mean, out.std_dev};
    for (std::size_t i = 0; i < 5; ++i) small_table_lookup(tables.data() + i * kSmallTable, bin, count, outputs[i]);
    const std::size_t atoms = tables.size() / kSmallTable - 5;
    for (std::size_t k = 0; k < atoms; ++k) {
        small_table_lookup(tables.data() + (5 + k) * kSmallTable, bin, count, out.atom_mass.data() + k * kBlock);
    }
}

HYBRIDTRAV_VECTOR_CLONES void write_block_per_cell(std::ptrdiff_t start, std::ptrdiff_t count, const PriorCellLayers& io,
                                                   const PerCellValues& per_cell, const BlockValues& v) {
    const auto write = [&](float* out, const float* value) {
        for (std::ptrdiff_t c = 0; c < count; ++c) out[start + c] = v.known_flag[c] != 0.0f ? value[c] : kNaN;
    };
    write(io.traversable, v.lethal);
    write(io.expected, v.mean_cost);
    write(io.risk, v.risk_value);
    write(io.sem_mean, per_cell.mean);
    write(io.sem_std, per_cell.std_dev);
}

// Writes a block's values into cells start + [0, count).
HYBRIDTRAV_VECTOR_CLONES void write_block(const PriorCellModel& m, std::ptrdiff_t start, std::ptrdiff_t count,
                                          const PriorCellLayers& io, const BlockValues& v) {
    const auto write = [&](float* out, const float* value) {
        for (std::ptrdiff_t c = 0; c < count; ++c) out[start + c] = v.known_flag[c] != 0.0f ? value[c] : kNaN;
    };
    const auto constant = [&](float* out, float value) {
        for (std::ptrdiff_t c = 0; c < count; ++c) out[start + c] = v.known_flag[c] != 0.0f ? value : kNaN;
    };
    write(io.traversable, v.lethal);
    write(io.expected, v.mean_cost);
    write(io.risk, v.risk_value);
    constant(io.sem_mean, m.mean);
    constant(io.sem_std, m.std_dev);
}

// Writes gathered values back to their cells start + index[i].
void scatter_block(const PriorCellModel& m, std::ptrdiff_t start, const unsigned short* index, std::ptrdiff_t count,
                   const PriorCellLayers& io, const BlockValues& v) {
    for (std::ptrdiff_t i = 0; i < count; ++i) {
        const std::ptrdiff_t cell = start + index[i];
        const bool known = v.known_flag[i] != 0.0f;
        io.traversable[cell] = known ? v.lethal[i] : kNaN;
        io.expected[cell] = known ? v.mean_cost[i] : kNaN;
        io.risk[cell] = known ? v.risk_value[i] : kNaN;
        io.sem_mean[cell] = known ? m.mean : kNaN;
        io.sem_std[cell] = known ? m.std_dev : kNaN;
    }
}

}  // namespace

PriorCellModel prior_cell_model(const RiskClassModel& classes, std::size_t index, float semantic_weight, float tail) {
    const ClassMoments& moments = classes.prior_moments(index);
    const std::vector<float>& prior = classes.prior(index);
    PriorCellModel model;
    model.semantic_weight = semantic_weight;
    model.tail = tail;
    model.lethal_mass = moments.lethal_mass;
    model.mean = moments.mean;
    model.std_dev = moments.std_dev;
    model.safe_mass = moments.safe.mass;
    model.safe_cost_sum = moments.safe.cost_sum;
    for (std::size_t k : classes.safe_order()) {
        model.atom_mass.push_back(prior[k]);
        model.atom_cost.push_back(semantic_weight * classes.cost()[k]);
    }
    return model;
}

void prior_cells_risk(const RiskClassModel& classes, const std::vector<PriorCellModel>& models, std::ptrdiff_t n,
                      const PriorCellLayers& io) {
    BlockValues values;
    unsigned char bins[kBlock];
    unsigned short order[kBlock];  // the block's cells sorted by bin
    float pg[kBlock], gs[kBlock], z[kBlock];
    PerCellValues per_cell;
    per_cell.atom_mass.resize(models[0].atom_mass.size() * kBlock);
    std::int32_t bin_index[kBlock];
    const bool lookup = models.size() <= kSmallTable && small_table_lookup_available();
    const std::vector<float> lookup_tables = lookup ? model_tables(models) : std::vector<float>();
    for (std::ptrdiff_t start = 0; start < n; start += kBlock) {
        const std::ptrdiff_t count = std::min(kBlock, n - start);
        const CellInputs block{io.p_geo + start, io.safe + start, io.elevation + start};
        if (!classes.by_slope()) {
            block_values(models.back(), count, block, values);
            write_block(models.back(), start, count, io, values);
            continue;
        }
        classes.priors_of_slopes(io.slope + start, count, bins);
        // The slope of a plane fit is smooth: a block's bins come in runs, each priced in place
        // under its prior; where noise breaks them into many short runs, gather each bin's cells.
        std::ptrdiff_t runs = 1;
        for (std::ptrdiff_t c = 1; c < count; ++c) runs += bins[c] != bins[c - 1] ? 1 : 0;
        if (runs * kShortRun <= count) {
            for (std::ptrdiff_t from = 0; from < count;) {
                std::ptrdiff_t to = from + 1;
                while (to < count && bins[to] == bins[from]) ++to;
                const PriorCellModel& model = models[bins[from]];
                const CellInputs run{block.p_geo + from, block.safe + from, block.elevation + from};
                block_values(model, to - from, run, values);
                write_block(model, start + from, to - from, io, values);
                from = to;
            }
            continue;
        }
        if (lookup) {  // each cell looks its bin's values up (vectorised)
            for (std::ptrdiff_t c = 0; c < count; ++c) bin_index[c] = bins[c];
            look_up_per_cell(lookup_tables, bin_index, count, per_cell);
            block_values_per_cell(models[0], per_cell, count, block, values);
            write_block_per_cell(start, count, io, per_cell, values);
            continue;
        }
        std::ptrdiff_t in_bin[kMaxPriors] = {};
        for (std::ptrdiff_t c = 0; c < count; ++c) ++in_bin[bins[c]];
        std::ptrdiff_t first[kMaxPriors + 1] = {};
        for (std::size_t b = 0; b < models.size(); ++b) first[b + 1] = first[b] + in_bin[b];
        std::ptrdiff_t next[kMaxPriors];
        std::copy(first, first + models.size(), next);
        for (std::ptrdiff_t c = 0; c < count; ++c) order[next[bins[c]]++] = static_cast<unsigned short>(c);
        for (std::size_t b = 0; b < models.size(); ++b) {
            const std::ptrdiff_t m = in_bin[b];
            if (m == 0) continue;
            const unsigned short* index = order + first[b];
            for (std::ptrdiff_t i = 0; i < m; ++i) {
                pg[i] = block.p_geo[index[i]];
                gs[i] = block.safe[index[i]];
                z[i] = block.elevation[index[i]];
            }
            block_values(models[b], m, {pg, gs, z}, values);
            scatter_block(models[b], start, index, m, io, values);
        }
    }
}

}  // namespace hybridtrav::detail
