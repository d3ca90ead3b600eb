// One thread integrates while another reads snapshots: every snapshot must show whole scans only.
// Also meant to run under ThreadSanitizer (HYBRIDTRAV_SANITIZER=thread).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "hybridtrav/elevation_mapper.hpp"

using namespace hybridtrav;

TEST(ElevationMapperConcurrency, SnapshotsNeverShowAHalfIntegratedScan) {
    MapperConfig config;
    config.length_x = config.length_y = 10.0;
    config.resolution = 0.1;
    config.sensor.type = SensorNoiseType::perfect;
    config.preprocessing.min_range = 0.0;
    ElevationMapper mapper(config);
    // A flat 6 m x 6 m patch of points 1 m below the sensor, one per cell: every scan touches the
    // same cells and stamps them all with its own time.
    std::vector<float> xyz;
    for (int i = 0; i < 60; ++i) {
        for (int j = 0; j < 60; ++j) xyz.insert(xyz.end(), {-3.0f + 0.1f * i + 0.05f, -3.0f + 0.1f * j + 0.05f, -1.0f});
    }
    const Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    constexpr int kScans = 60;
    std::atomic<bool> done{false};
    std::atomic<int> inconsistent{0}, snapshots{0};

    std::thread reader([&] {
        while (!done.load()) {
            const GridMap g = mapper.snapshot();
            const LayerMatrix& time = g.layer("time");
            float first = std::numeric_limits<float>::quiet_NaN();
            for (Eigen::Index k = 0; k < time.size(); ++k) {
                const float t = time.data()[k];
                if (std::isnan(t)) continue;
                if (std::isnan(first)) first = t;
                if (t != first) ++inconsistent;
            }
            ++snapshots;
        }
    });
    for (int k = 1; k <= kScans; ++k) {
        mapper.integrate(xyz.data(), xyz.size() / 3, T, nullptr, static_cast<double>(k));
        if (k % 10 == 0) mapper.move_to({0.0, 0.0});  // a no-op move shares the lock as well
    }
    // Let the reader take at least one snapshot of the final map before stopping.
    const int seen = snapshots.load();
    while (snapshots.load() < seen + 2) std::this_thread::yield();
    done = true;
    reader.join();
    EXPECT_EQ(inconsistent.load(), 0);
    EXPECT_GT(snapshots.load(), 1);
    const GridMap final_map = mapper.snapshot();
    EXPECT_EQ(final_map.at("time", *index_of(final_map.geometry(), {0.05, 0.05})), static_cast<float>(kScans));
    EXPECT_EQ(mapper.scan_count(), static_cast<std::uint64_t>(kScans));
}
