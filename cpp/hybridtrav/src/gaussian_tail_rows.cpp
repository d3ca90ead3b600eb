// Q(z) for a row of values in float, vectorisable (see gaussian_tail_rows.hpp).
#include "hybridtrav/gaussian_tail_rows.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "vector_clones.hpp"

namespace hybridtrav {
namespace {

// exp(y) for y in [-33, 0]: y = n ln 2 + r with n the nearest integer to y / ln 2 (rounded by adding
// and subtracting 1.5 * 2^23, exact in float), |r| <= ln 2 / 2, and e^r from its Taylor polynomial
// of degree 7 (relative error < 4e-9 there); 2^n written into the exponent bits (n >= -48: normal).
inline float exp_negative(float y) {
    constexpr float kRound = 12582912.0f;  // 1.5 * 2^23
    constexpr float kLog2e = 1.44269504f, kLn2High = 0.693145752f, kLn2Low = 1.42860677e-6f;
    const float n = (y * kLog2e + kRound) - kRound;
    const float r = (y - n * kLn2High) - n * kLn2Low;  // Cody and Waite: ln 2 in two parts
    float p = 1.0f / 5040.0f;
    p = p * r + 1.0f / 720.0f;
    p = p * r + 1.0f / 120.0f;
    p = p * r + 1.0f / 24.0f;
    p = p * r + 1.0f / 6.0f;
    p = p * r + 0.5f;
    p = p * r + 1.0f;
    p = p * r + 1.0f;
    const std::int32_t bits = (static_cast<std::int32_t>(n) + 127) << 23;
    float scale;
    std::memcpy(&scale, &bits, sizeof scale);
    return p * scale;
}

}  // namespace

HYBRIDTRAV_VECTOR_CLONES void gaussian_upper_tail_row(const float* z, float* out, int n) {
    constexpr float kInvSqrt2 = 0.707106781f;
    for (int i = 0; i < n; ++i) {
        const float value = z[i];
        // NaN in, NaN out (below); a NaN must not reach exp_negative, whose float-to-int conversion
        // and exponent shift are undefined for it, so it is computed on 0 (a select: vectorises).
        const float finite = value == value ? value : 0.0f;
        const float a = std::min(std::fabs(finite), 8.0f);  // Q(8) = 6e-16 (min: fmin does not vectorise)
        const float x = a * kInvSqrt2;
        const float t = 1.0f / (1.0f + 0.3275911f * x);
        float poly = 1.061405429f;
        poly = poly * t - 1.453152027f;
        poly = poly * t + 1.421413741f;
        poly = poly * t - 0.284496736f;
        poly = poly * t + 0.254829592f;
        const float tail = 0.5f * (poly * t) * exp_negative(-x * x);
        const float cut = a >= 8.0f ? 0.0f : tail;
        const float signed_tail = value > 0.0f ? cut : 1.0f - cut;
        out[i] = value == value ? signed_tail : value;
    }
}

}  // namespace hybridtrav
