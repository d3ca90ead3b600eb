// Motion primitives and footprint sweeps: lattice headings, exact end states, sample spacing,
// curvature within the turning radius, reverse = forward mirrored, sweep weights.
#include <gtest/gtest.h>

#include <cmath>

#include "hybridtrav/footprint.hpp"
#include "hybridtrav/footprint_cost.hpp"
#include "hybridtrav/motion_primitives.hpp"

using namespace hybridtrav;

namespace {

LatticePlannerSettings robot(int bins) {
    LatticePlannerSettings s;
    s.footprint_length = 1.55;
    s.footprint_width = 0.55;
    s.min_turning_radius = 1.2;
    s.yaw_bins = bins;
    s.allow_reverse = true;
    return s;
}

}  // namespace

TEST(MotionPrimitives, SixteenHeadingsAreTheSmallCellVectors) {
    const MotionPrimitiveSet set(robot(16), 0.1);
    ASSERT_EQ(set.headings(), 16);
    const double expected[] = {0.0, std::atan2(1, 2), M_PI / 4, std::atan2(2, 1), M_PI / 2};
    for (int h = 0; h < 5; ++h) EXPECT_NEAR(set.yaw(h), expected[h], 1e-12) << h;
    EXPECT_NEAR(set.yaw(8), M_PI, 1e-12);
    EXPECT_EQ(set.nearest_heading(0.4), 1);
    EXPECT_EQ(set.nearest_heading(-M_PI + 0.01), 8);
    EXPECT_EQ(set.nearest_heading(2 * M_PI + 0.01), 0);
}

TEST(MotionPrimitives, HeadingsAreIncreasingAndNearlyUniformForAnyBinCount) {
    for (int bins : {8, 16, 32, 72}) {
        const MotionPrimitiveSet set(robot(bins), 0.1);
        const double spacing = 2 * M_PI / bins;
        for (int h = 0; h < bins; ++h) {
            const double next = h + 1 < bins ? set.yaw(h + 1) : set.yaw(0) + 2 * M_PI;
            const double gap = wrap_angle(next - set.yaw(h));
            EXPECT_GT(gap, 0.4 * spacing) << bins << " bins, heading " << h;
            EXPECT_LT(gap, 1.6 * spacing) << bins << " bins, heading " << h;
        }
    }
}

TEST(MotionPrimitives, EveryPrimitiveEndsExactlyOnItsStateAndRespectsTheTurningRadius) {
    const LatticePlannerSettings s = robot(16);
    const double res = 0.1;
    const MotionPrimitiveSet set(s, res);
    for (int h = 0; h < set.headings(); ++h) {
        int turns = 0;
        for (const MotionPrimitive& p : set.from(h)) {
            ASSERT_FALSE(p.samples.empty());
            const Eigen::Vector3d& end = p.samples.back();
            EXPECT_DOUBLE_EQ(end.x(), p.end_dcol * res);
            EXPECT_DOUBLE_EQ(end.y(), p.end_drow * res);
            EXPECT_NEAR(wrap_angle(end.z() - set.yaw(p.end_heading)), 0.0, 1e-12);
            Eigen::Vector3d previous(0, 0, set.yaw(h));
            for (const Eigen::Vector3d& sample : p.samples) {
                const double moved = (sample.head<2>() - previous.head<2>()).norm();
                const double turned = std::abs(wrap_angle(sample.z() - previous.z()));
                if (p.kind == MotionPrimitive::Kind::rotate) {
                    EXPECT_EQ(moved, 0.0);
                    // the far corner (circumradius 0.82 m) moves at most one cell
                    EXPECT_LE(turned * 0.5 * std::hypot(1.55, 0.55), res + 1e-9);
                } else {
                    EXPECT_LE(moved, res + 1e-9);
                    EXPECT_LE(turned, 1.001 * moved / s.min_turning_radius + 1e-9);  // curvature <= 1 / R (chord ~ arc)
                }
                previous = sample;
            }
            if (p.kind != MotionPrimitive::Kind::rotate) {
                EXPECT_GE(p.length + 1e-9, std::hypot(p.end_dcol, p.end_drow) * res);
                if (p.end_heading == h) {  // straight: a whole number of cell vectors, the nearest to step_length
                    EXPECT_NEAR(p.length, s.step_length, 0.5 * std::hypot(2, 1) * res + 1e-9);
                } else {  // turns: the shortest at least step_length long
                    EXPECT_GE(p.length, s.step_length - 1e-9);
                    EXPECT_LE(p.length, 2.5 * s.step_length);
                }
            }
            turns += p.kind == MotionPrimitive::Kind::forward && p.end_heading != h;
        }
        EXPECT_EQ(turns, 2) << "heading " << h;  // one to each side
    }
}

TEST(MotionPrimitives, ReverseIsForwardMirroredThroughTheStart) {
    const MotionPrimitiveSet set(robot(16), 0.1);
    const auto& from = set.from(3);
    const std::size_t forward = 3;  // straight + 2 turns, then their reverses, then 2 rotations
    ASSERT_EQ(from.size(), 2 * forward + 2);
    for (std::size_t i = 0; i < forward; ++i) {
        const MotionPrimitive& f = from[i];
        const MotionPrimitive& r = from[i + forward];
        EXPECT_EQ(r.kind, MotionPrimitive::Kind::reverse);
        EXPECT_EQ(r.end_dcol, -f.end_dcol);
        EXPECT_EQ(r.end_heading, f.end_heading);
        EXPECT_DOUBLE_EQ(r.base_cost, f.length * 2.0);  // reverse_penalty
    }
}

TEST(FootprintSweep, OnePoseIsTheRectangleAndWeightsSumToThePoseCount) {
    const double res = 0.1;
    const FootprintSweep one = sweep_footprint({Eigen::Vector3d(0, 0, 0)}, 1.55, 0.55, res);
    EXPECT_EQ(one.pose_cells.size(), 75u);  // centres |x| <= 0.7 (15) by |y| <= 0.2 (5)
    EXPECT_EQ(one.union_cells.size(), 75u);
    EXPECT_EQ(one.reach, 7);
    const MotionPrimitiveSet set(robot(16), res);
    for (const MotionPrimitive& p : set.from(1)) {
        const FootprintSweep sweep = sweep_footprint(p.samples, 1.55, 0.55, res);
        EXPECT_EQ(sweep.poses(), static_cast<int>(p.samples.size()));
        double total = 0;
        for (float w : sweep.union_weights) total += w;
        EXPECT_NEAR(total, sweep.poses(), 1e-4);
        EXPECT_LT(sweep.union_cells.size(), sweep.pose_cells.size() + 1);
    }
}
