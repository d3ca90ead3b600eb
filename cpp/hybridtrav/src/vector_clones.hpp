#pragma once
// HYBRIDTRAV_VECTOR_CLONES marks a hot row loop to be compiled twice, for the baseline x86-64
// (SSE2, what the shipped build targets) and for AVX2, with the choice made once at load time by
// the CPU (GCC's target_clones: an ifunc resolved by the dynamic loader). The risk layers' row loops
// vectorise; AVX2 runs them 8 floats at a time instead of 4 without a -march flag that would make
// the library fail on an older CPU.
//
// FMA is deliberately not enabled: GCC would contract a * b + c into one rounding, and the clones
// would then differ from the baseline (and from the Python reference's float order) in the last
// bit. Every operation here is an IEEE float operation lane by lane, and GCC does not reorder float
// sums without -ffast-math, so both clones give the same bits.
//
// Elsewhere (other compilers, other targets, no ifunc) the macro is empty: one baseline function.
// Also under ThreadSanitizer: the dynamic loader runs ifunc resolvers before the TSan runtime is
// initialised, and every test binary then crashed at start (make test-sanitizers).

#include <cstddef>  // (defines __GLIBC__ where the C library is glibc)

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && defined(__GLIBC__) && \
    !defined(HYBRIDTRAV_NO_VECTOR_CLONES) && !defined(__SANITIZE_THREAD__)
#define HYBRIDTRAV_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define HYBRIDTRAV_VECTOR_CLONES
#endif
