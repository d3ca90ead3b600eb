// van Herk / Gil-Werman sliding extrema against a brute-force window scan, NaN included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "hybridtrav/sliding_extrema.hpp"
#include "hybridtrav/summed_area.hpp"

using hybridtrav::LayerMatrix;

namespace {
float brute(const LayerMatrix& in, int r, int c, int half, bool maximum) {
    float best = std::numeric_limits<float>::quiet_NaN();
    for (int i = std::max(0, r - half); i <= std::min<int>(in.rows() - 1, r + half); ++i) {
        for (int j = std::max(0, c - half); j <= std::min<int>(in.cols() - 1, c + half); ++j) {
            const float v = in(i, j);
            if (std::isnan(v)) continue;
            if (std::isnan(best) || (maximum ? v > best : v < best)) best = v;
        }
    }
    return best;
}
}  // namespace

TEST(SlidingExtrema, MatchesBruteForceWithHolesAndHugeWindows) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> value(-2.0f, 2.0f);
    LayerMatrix in(13, 17);
    for (int i = 0; i < in.size(); ++i) in.data()[i] = (i % 7 == 3) ? std::numeric_limits<float>::quiet_NaN() : value(rng);
    for (int half : {0, 1, 2, 5, 20}) {
        LayerMatrix high, low, range;
        hybridtrav::sliding_max(in, half, high);
        hybridtrav::sliding_min(in, half, low);
        hybridtrav::sliding_range(in, half, range);
        for (int r = 0; r < in.rows(); ++r) {
            for (int c = 0; c < in.cols(); ++c) {
                const float bh = brute(in, r, c, half, true);
                const float bl = brute(in, r, c, half, false);
                if (std::isnan(bh)) {
                    EXPECT_TRUE(std::isnan(high(r, c)));
                    EXPECT_TRUE(std::isnan(low(r, c)));
                    EXPECT_TRUE(std::isnan(range(r, c)));
                } else {
                    EXPECT_EQ(high(r, c), bh) << half << " " << r << " " << c;
                    EXPECT_EQ(low(r, c), bl) << half << " " << r << " " << c;
                    EXPECT_EQ(range(r, c), bh - bl) << half << " " << r << " " << c;
                }
            }
        }
    }
}

TEST(SlidingExtrema, AllUnknownStaysUnknownAndBadHalfWidthIsRefused) {
    LayerMatrix in = LayerMatrix::Constant(4, 5, std::numeric_limits<float>::quiet_NaN());
    in(0, 0) = 1.0f;
    LayerMatrix out;
    hybridtrav::sliding_max(in, 1, out);
    EXPECT_EQ(out(1, 1), 1.0f);
    EXPECT_TRUE(std::isnan(out(3, 4)));
    EXPECT_THROW(hybridtrav::sliding_max(in, -1, out), std::invalid_argument);
}

TEST(SummedAreaTable, BoxSumsAreClippedToTheGrid) {
    hybridtrav::SummedAreaTable<double> table;
    table.build(3, 4, [](int r, int c) { return 10.0 * r + c; });
    EXPECT_DOUBLE_EQ(table.box_sum(0, 0, 2, 3), 6 + 10 * 4 + 6 + 20 * 4 + 6);  // every cell: 138
    EXPECT_DOUBLE_EQ(table.box_sum(1, 1, 1, 2), 11 + 12);
    EXPECT_DOUBLE_EQ(table.centered_sum(0, 0, 1), 0 + 1 + 10 + 11);               // clipped corner
    EXPECT_DOUBLE_EQ(table.box_sum(5, 5, 9, 9), 0.0);                             // outside
}
