// The AVX2 permute lookup (see small_table_lookup.hpp).
#include "small_table_lookup.hpp"

#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#include <immintrin.h>
#define HYBRIDTRAV_PERMUTE_LOOKUP 1
#endif

namespace hybridtrav::detail {

#if defined(HYBRIDTRAV_PERMUTE_LOOKUP)

bool small_table_lookup_available() {
    static const bool available = [] {
        __builtin_cpu_init();  // (idempotent; needed if this ran before libgcc's own initialiser)
        return __builtin_cpu_supports("avx2") != 0;
    }();
    return available;
}

// (compiled for AVX2 alone, called only where the CPU has it)
__attribute__((target("avx2"))) void small_table_lookup(const float* table, const std::int32_t* index, std::ptrdiff_t count,
                                                        float* out) {
    const __m256 values = _mm256_loadu_ps(table);
    std::ptrdiff_t i = 0;
    for (; i + 8 <= count; i += 8) {
        const __m256i at = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(index + i));
        _mm256_storeu_ps(out + i, _mm256_permutevar8x32_ps(values, at));
    }
    for (; i < count; ++i) out[i] = table[index[i]];
}

#else

bool small_table_lookup_available() { return false; }

void small_table_lookup(const float* table, const std::int32_t* index, std::ptrdiff_t count, float* out) {
    for (std::ptrdiff_t i = 0; i < count; ++i) out[i] = table[index[i]];
}

#endif

}  // namespace hybridtrav::detail
