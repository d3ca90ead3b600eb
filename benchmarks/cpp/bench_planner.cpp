// Lattice planner speed: 15 m ahead on 400 x 400 cost maps at 0.1 m (Warthog footprint), single
// thread. The maps are generated (deterministic seeds): smooth terrain cost 0 .. 0.5, about 60
// lethal boulders of 0.2 .. 0.6 m radius, 4 % unknown cells in patches, and a wall with a gap
// across the direct line, so that the search has to find its way. Rows are JSON for benchmarks/run.py.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "hybridtrav/lattice_planner.hpp"

using namespace hybridtrav;

namespace {

GridMap cost_map(unsigned seed) {
    GridMap map({40.0, 40.0}, 0.1, {0.0, 0.0});
    map.add_layer("cost", 0.0f);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double fx = 0.2 + 0.3 * u(rng), fy = 0.2 + 0.3 * u(rng), phase = 6.3 * u(rng);
    struct Disc { double x, y, r; };
    std::vector<Disc> boulders, unknown;
    for (int i = 0; i < 60; ++i) boulders.push_back({-20 + 40 * u(rng), -20 + 40 * u(rng), 0.2 + 0.4 * u(rng)});
    for (int i = 0; i < 40; ++i) unknown.push_back({-20 + 40 * u(rng), -20 + 40 * u(rng), 0.5 + 0.7 * u(rng)});
    const double gap_y = -4.0 + 8.0 * u(rng);  // the wall at x = 2 has a 3 m gap centred here
    for (int r = 0; r < map.rows(); ++r) {
        for (int c = 0; c < map.cols(); ++c) {
            const Eigen::Vector2d p = position_of(map.geometry(), {r, c});
            float cost = static_cast<float>(0.25 + 0.25 * std::sin(fx * p.x() + phase) * std::cos(fy * p.y()));
            for (const Disc& d : unknown) {
                if (std::hypot(p.x() - d.x, p.y() - d.y) < d.r) cost = std::numeric_limits<float>::quiet_NaN();
            }
            for (const Disc& d : boulders) {
                if (std::hypot(p.x() - d.x, p.y() - d.y) < d.r) cost = 1.0f;
            }
            if (p.x() >= 2.0 && p.x() <= 2.4 && std::abs(p.y()) < 8.0 && std::abs(p.y() - gap_y) > 1.5) cost = 1.0f;
            // The robot's start and goal areas stay clear (a planner benchmark, not a blocked-start test).
            if (std::hypot(p.x() + 7.5, p.y()) < 1.5 || std::hypot(p.x() - 7.5, p.y()) < 1.5) cost = 0.1f;
            map.set("cost", {r, c}, cost);
        }
    }
    return map;
}

struct Timing {
    double wall_ms, cpu_ms;  // medians over the repeats
    PlanResult result;
};

double thread_cpu_ms() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// Wall time and this thread's CPU time (the machine is shared: CPU time is what the search itself
// costs, wall time what a caller waits).
Timing time_plan(const LatticePlanner& planner, const GridMap& map, int repeats) {
    const Eigen::Vector3d start(-7.5, 0.0, 0.0);
    const Eigen::Vector2d goal(7.5, 0.0);
    Timing t{0, 0, planner.plan(map, "cost", start, goal)};  // warm-up; builds the primitives once
    std::vector<double> wall, cpu;
    for (int i = 0; i < repeats; ++i) {
        const double c0 = thread_cpu_ms();
        const auto t0 = std::chrono::steady_clock::now();
        t.result = planner.plan(map, "cost", start, goal);
        wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        cpu.push_back(thread_cpu_ms() - c0);
    }
    t.wall_ms = median(wall);
    t.cpu_ms = median(cpu);
    return t;
}

LatticePlannerSettings warthog(double heuristic_weight) {
    LatticePlannerSettings s;  // defaults: 1.52 x 1.38 m, 16 headings, 0.5 m steps, cost_weight 10
    s.min_turning_radius = 1.0;
    s.heuristic_weight = heuristic_weight;
    return s;
}

std::string describe(const LatticePlannerSettings& s) {
    char text[400];
    std::snprintf(text, sizeof text,
                  "footprint %.2f x %.2f m, R %.1f m, %d headings, step %.1f m, reverse %s, rotate %.1f m/rad, "
                  "cost_weight %.0f, unknown fixed_cost %.1f max %.1f, goal tol %.1f m, grid heuristic %s, "
                  "heuristic_weight %.2f",
                  s.footprint_length, s.footprint_width, s.min_turning_radius, s.yaw_bins, s.step_length,
                  s.allow_reverse ? "x2" : "off", s.rotation_cost, s.cost_weight, s.unknown_cost,
                  s.max_unknown_fraction, s.goal_tolerance_xy, s.grid_heuristic ? "on" : "off", s.heuristic_weight);
    return text;
}

}  // namespace

int main() {
    const unsigned seeds[] = {1, 2, 3, 4, 5};
    std::vector<GridMap> maps;
    for (unsigned seed : seeds) maps.push_back(cost_map(seed));
    const int n = static_cast<int>(maps.size());

    // The optimum (heuristic_weight 1) first: the weighted searches' costs are compared with it.
    std::vector<double> optimum;
    struct Variant { std::string name; LatticePlannerSettings settings; const char* target; int repeats; };
    std::vector<Variant> variants;
    variants.push_back({", optimal (heuristic_weight 1)", warthog(1.0), "", 5});
    variants.push_back({"", warthog(1.5), "<= 50 ms", 15});
    LatticePlannerSettings reverse = warthog(1.5);
    reverse.allow_reverse = true;
    variants.push_back({", reverse allowed", reverse, "", 9});
    LatticePlannerSettings fine = warthog(1.5);
    fine.yaw_bins = 32;
    variants.push_back({", 32 headings", fine, "", 9});

    for (const Variant& v : variants) {
        const LatticePlanner planner(v.settings);
        std::vector<double> wall, cpu, ratio;
        int successes = 0;
        long expansions = 0;
        for (int i = 0; i < n; ++i) {
            const Timing t = time_plan(planner, maps[static_cast<std::size_t>(i)], v.repeats);
            wall.push_back(t.wall_ms);
            cpu.push_back(t.cpu_ms);
            successes += t.result.ok();
            expansions += t.result.expansions;
            if (optimum.size() < maps.size()) optimum.push_back(t.result.cost);
            ratio.push_back(t.result.cost / optimum[static_cast<std::size_t>(i)]);
        }
        char summary[200];
        std::snprintf(summary, sizeof summary,
                      "; %d/%d paths, mean %ld expansions, cost / optimum mean %.3f worst %.3f; per map CPU ms",
                      successes, n, expansions / n, std::accumulate(ratio.begin(), ratio.end(), 0.0) / n,
                      *std::max_element(ratio.begin(), ratio.end()));
        std::string per_map;
        for (double c : cpu) per_map += " " + std::to_string(static_cast<int>(std::lround(c)));
        const std::string note = describe(v.settings) + "; generated maps seeds 1-5, single thread, median of " +
                                 std::to_string(v.repeats) + " repeats per map, then the median map" + summary +
                                 per_map;
        bench::row("plan 15 m ahead, 400 x 400 at 0.1 m, wall, median map" + v.name, median(wall), "ms", v.target, note);
        bench::row("plan 15 m ahead, 400 x 400 at 0.1 m, thread CPU, median map" + v.name, median(cpu), "ms", v.target,
                   "shared machine: CPU time excludes waiting for a core");
        bench::row("plan 15 m ahead, 400 x 400 at 0.1 m, thread CPU, worst map" + v.name,
                   *std::max_element(cpu.begin(), cpu.end()), "ms", "", "");
    }
    // Building the primitives and their footprint sweeps: once per planner and resolution.
    const auto t0 = std::chrono::steady_clock::now();
    const LatticePlanner cold(warthog(1.5));
    cold.primitives(0.1);
    bench::row("build primitives + footprint sweeps (16 headings, 0.1 m)",
               std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(), "ms", "",
               "once per planner and map resolution, not in the figures above");
    return 0;
}
