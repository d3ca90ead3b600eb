#pragma once
// The upper tail of the standard normal, Q(z) = P(X > z), for a whole row of z at once (the geometric
// uncertainty's definition rows, geometric_uncertainty.hpp LethalEvent::kDefinition).
//
// Why beside gaussian_tail.hpp: in the lethal definition's mode every cell of a realistic map needs a
// tail for its step and one for its slope (the one-sided differences' spread is a few hundredths
// against a limit a few tenths away), and the table of gaussian_tail.hpp is read cell by cell (a
// gather GCC does not vectorise). Here erfc is Abramowitz & Stegun 7.1.26 (absolute error <= 1.5e-7,
// the Python reference's formula), with exp(-x^2) from a degree-7 polynomial after a round-to-nearest
// range reduction, all in float and branch-free, so that the loop vectorises. Q(z) = erfc(z / sqrt 2)
// / 2 is then within 4e-7 of the exact value (2.9e-7 measured on a dense sweep of [-10, 10], the float
// rounding near Q = 0.5; the Gaussian model itself is far coarser); |z| >= 8: 0 or 1; NaN: NaN.

namespace hybridtrav {

/// out[i] = Q(z[i]) for i in [0, n); `out` may be `z`.
void gaussian_upper_tail_row(const float* z, float* out, int n);

}  // namespace hybridtrav
