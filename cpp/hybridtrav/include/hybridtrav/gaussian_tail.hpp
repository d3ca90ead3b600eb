#pragma once
// Fast upper tail of the standard normal distribution, Q(z) = P(X > z) = erfc(z / sqrt 2) / 2,
// for the per-cell exceedance probabilities of geometric_uncertainty.hpp.
//
// Why not std::erfc: a 400 x 400 map with a realistic height noise needs the tail in every cell
// (the step's spread is a few centimetres against a 0.2 m limit), and glibc's erfcf was the largest
// single cost of the risk layers. Here Q is a piecewise cubic (Hermite: values and slopes -phi(z) of
// the exact Q at nodes 1/32 apart on [0, 8], computed once in double), Q(-z) = 1 - Q(z). The
// interpolation error is below h^4 / 384 * max|Q''''| = 1.5e-9 (h = 1/32, max |Q''''| = 0.56);
// with the rounding to float the result is within 4e-8 of the exact Q (tested on a dense sweep),
// i.e. within 1 ulp of a correctly rounded float near 0.5 and far better than the Gaussian model
// itself. |z| >= 8 gives 0 or 1 (Q(8) = 6e-16), as the callers' cut-off. Inline: it runs once per
// map cell.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cmath>

namespace hybridtrav {
namespace detail {

inline constexpr int kTailNodesPerUnit = 32;                   // h = 1/32
inline constexpr int kTailIntervals = 8 * kTailNodesPerUnit;   // [0, 8]

/// c0 + t (c1 + t (c2 + t c3)), t in [0, 1): one interval's Hermite cubic in power form.
struct TailCubic {
    double c0, c1, c2, c3;
};

extern const std::array<TailCubic, kTailIntervals> kGaussianTailTable;

}  // namespace detail

/// Q(z) = P(X > z) for X ~ N(0, 1), within 4e-8 (see the header comment); NaN for NaN.
inline float gaussian_upper_tail(float z) {
    if (std::isnan(z)) return z;
    const double a = std::fabs(static_cast<double>(z));
    if (a >= 8.0) return z > 0.0f ? 0.0f : 1.0f;
    const double u = a * detail::kTailNodesPerUnit;
    const int i = static_cast<int>(u);
    const double t = u - i;
    const detail::TailCubic& c = detail::kGaussianTailTable[static_cast<std::size_t>(i)];
    // (clamped: near z = 8 the cubic may undershoot the 1e-15 tail by its 1e-9 error)
    const double tail = std::max(c.c0 + t * (c.c1 + t * (c.c2 + t * c.c3)), 0.0);
    return static_cast<float>(z > 0.0f ? tail : 1.0 - tail);
}

}  // namespace hybridtrav
