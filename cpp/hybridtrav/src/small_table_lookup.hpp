#pragma once
// out[i] = table[index[i]] for a table of at most 8 floats, one AVX2 permute per 8 values (private
// to the risk fusion: the prior of each cell's slope bin). Where the CPU has no AVX2 (checked once,
// at run time: the shipped build targets the baseline x86-64), small_table_lookup_available() is
// false and the caller keeps its select chain, which the baseline's vector unit runs as fast as a
// scalar lookup would.

#include <cstddef>
#include <cstdint>

namespace hybridtrav::detail {

inline constexpr std::size_t kSmallTable = 8;

/// True where small_table_lookup runs the permute (x86-64 with AVX2 under GCC or Clang).
bool small_table_lookup_available();

/// out[i] = table[index[i]], i < count, every index in [0, kSmallTable). Copies: the same bits.
void small_table_lookup(const float* table, const std::int32_t* index, std::ptrdiff_t count, float* out);

}  // namespace hybridtrav::detail
