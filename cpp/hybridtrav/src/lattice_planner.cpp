// The lattice planner's front: input checks, start and goal checks, the search, the result.
#include "hybridtrav/lattice_planner.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "lattice_search.hpp"

namespace hybridtrav {
namespace {

std::string why(BlockReason reason, const LatticePlannerSettings& s) {
    std::ostringstream out;
    switch (reason) {
        case BlockReason::lethal_cell: out << "a cell under the footprint is lethal (cost >= " << s.lethal_cost << ")"; break;
        case BlockReason::off_map: out << "the footprint reaches beyond the map edge"; break;
        case BlockReason::unknown_cell: out << "unknown cells lie under the footprint (unknown policy: lethal)"; break;
        case BlockReason::unknown_fraction:
            out << "more than " << s.max_unknown_fraction << " of the cells under the footprint are unknown";
            break;
        case BlockReason::none: out << "it is drivable"; break;
    }
    return out.str();
}

std::string pose_string(double x, double y, double yaw) {
    std::ostringstream out;
    out << "(" << x << ", " << y << ", " << yaw << ")";
    return out.str();
}

CellIndex cell_inside(const GridMap& map, const Eigen::Vector2d& xy, const char* what) {
    if (!xy.allFinite()) throw std::invalid_argument(std::string(what) + " position must be finite");
    if (auto cell = index_of(map.geometry(), xy)) return *cell;
    const Eigen::Vector2d low = position_of(map.geometry(), {0, 0}).array() - 0.5 * map.resolution();
    const Eigen::Vector2d high = low + map.length();
    std::ostringstream out;
    out << what << " (" << xy.x() << ", " << xy.y() << ") lies outside the map [" << low.x() << ", " << high.x()
        << ") x [" << low.y() << ", " << high.y() << ")";
    throw std::invalid_argument(out.str());
}

}  // namespace

const char* plan_status_name(PlanStatus status) {
    switch (status) {
        case PlanStatus::success: return "success";
        case PlanStatus::start_blocked: return "start_blocked";
        case PlanStatus::goal_blocked: return "goal_blocked";
        case PlanStatus::goal_enclosed: return "goal_enclosed";
        case PlanStatus::budget_exhausted: return "budget_exhausted";
    }
    return "goal_enclosed";
}

LatticePlanner::LatticePlanner(const LatticePlannerSettings& settings) : settings_(settings) { settings_.validate(); }

std::shared_ptr<const LatticeSweeps> LatticePlanner::lattice(double resolution) const {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    if (!cache_ || cache_->primitives.resolution() != resolution) {
        cache_ = std::make_shared<const LatticeSweeps>(settings_, resolution);
    }
    return cache_;
}

std::shared_ptr<const MotionPrimitiveSet> LatticePlanner::primitives(double resolution) const {
    auto sweeps = lattice(resolution);
    return {sweeps, &sweeps->primitives};
}

PlanResult LatticePlanner::plan(const GridMap& map, const std::string& cost_layer, const Eigen::Vector3d& start,
                                const Eigen::Vector2d& goal_xy, std::optional<double> goal_yaw) const {
    if (!map.has_layer(cost_layer)) throw std::invalid_argument("GridMap has no layer '" + cost_layer + "' to plan on");
    if (!start.allFinite()) throw std::invalid_argument("start pose (x, y, yaw) must be finite");
    if (goal_yaw && !std::isfinite(*goal_yaw)) throw std::invalid_argument("goal yaw must be finite");
    const CellIndex start_cell = cell_inside(map, start.head<2>(), "start");
    const CellIndex goal_cell = cell_inside(map, goal_xy, "goal");
    const double res = map.resolution();
    if (static_cast<double>(map.geometry().cell_count()) * settings_.yaw_bins >= 4294967295.0) {
        throw std::invalid_argument("map of " + std::to_string(map.rows()) + " x " + std::to_string(map.cols()) +
                                    " cells is too large for the lattice planner at " +
                                    std::to_string(settings_.yaw_bins) + " headings (2^32 states)");
    }
    const std::shared_ptr<const LatticeSweeps> lattice = this->lattice(res);
    const MotionPrimitiveSet& primitives = lattice->primitives;
    const PlanningCostGrid grid(map, cost_layer, lattice->reach + 1);
    const LatticePlannerSettings& s = settings_;

    detail::SearchProblem problem;
    problem.grid = &grid;
    problem.lattice = lattice.get();
    problem.settings = &s;
    problem.resolution = res;
    problem.start_row = start_cell.row;
    problem.start_col = start_cell.col;
    problem.start_heading = primitives.nearest_heading(start.z());
    problem.goal_headings.assign(static_cast<std::size_t>(primitives.headings()), goal_yaw ? 0 : 1);
    if (goal_yaw) {
        for (int h = 0; h < primitives.headings(); ++h) {
            problem.goal_headings[h] = std::abs(wrap_angle(primitives.yaw(h) - *goal_yaw)) <= s.goal_tolerance_yaw;
        }
        if (std::find(problem.goal_headings.begin(), problem.goal_headings.end(), 1) == problem.goal_headings.end()) {
            throw std::invalid_argument("goal_tolerance_yaw " + std::to_string(s.goal_tolerance_yaw) +
                                        " rad holds no lattice heading near the goal yaw; raise it to at least half "
                                        "the heading spacing (" + std::to_string(M_PI / primitives.headings()) + ")");
        }
    }
    // The goal region: the goal's cell and every cell centre within goal_tolerance_xy.
    const Eigen::Vector2d origin = position_of(map.geometry(), {0, 0});
    problem.goal_col = (goal_xy.x() - origin.x()) / res;
    problem.goal_row = (goal_xy.y() - origin.y()) / res;
    problem.goal_cells.assign(map.geometry().cell_count(), 0);
    const double tolerance = s.goal_tolerance_xy / res;
    problem.goal_reach = std::max(tolerance, std::hypot(goal_cell.row - problem.goal_row, goal_cell.col - problem.goal_col));
    std::vector<CellIndex> goal_cells{goal_cell};
    problem.goal_cells[static_cast<std::size_t>(goal_cell.row) * map.cols() + goal_cell.col] = 1;
    const int reach = static_cast<int>(std::ceil(tolerance)) + 1;
    for (int r = goal_cell.row - reach; r <= goal_cell.row + reach; ++r) {
        for (int c = goal_cell.col - reach; c <= goal_cell.col + reach; ++c) {
            if (!grid.inside(r, c) || std::hypot(r - problem.goal_row, c - problem.goal_col) > tolerance) continue;
            auto& flag = problem.goal_cells[static_cast<std::size_t>(r) * map.cols() + c];
            if (!flag) goal_cells.push_back({r, c});
            flag = 1;
        }
    }

    PlanResult result;
    const double start_yaw = primitives.yaw(problem.start_heading);
    const Eigen::Vector2d start_xy = position_of(map.geometry(), start_cell);
    // The start and goal poses themselves.
    const BlockReason start_block =
        cost_of_sweep(grid, start_cell.row, start_cell.col, lattice->state_sweeps[problem.start_heading], s).blocked;
    if (start_block != BlockReason::none) {
        result.status = PlanStatus::start_blocked;
        result.block_reason = start_block;
        result.message = "start pose " + pose_string(start_xy.x(), start_xy.y(), start_yaw) + " is blocked: " +
                         why(start_block, s);
        return result;
    }
    BlockReason goal_block = BlockReason::none;
    bool goal_free = false;
    for (std::size_t i = 0; i < goal_cells.size() && !goal_free; ++i) {
        for (int h = 0; h < primitives.headings() && !goal_free; ++h) {
            if (!problem.goal_headings[h]) continue;
            const BlockReason b = cost_of_sweep(grid, goal_cells[i].row, goal_cells[i].col, lattice->state_sweeps[h], s).blocked;
            goal_free = b == BlockReason::none;
            if (i == 0 && goal_block == BlockReason::none) goal_block = b;
        }
    }
    if (!goal_free) {
        result.status = PlanStatus::goal_blocked;
        result.block_reason = goal_block;
        result.message = "goal (" + std::to_string(goal_xy.x()) + ", " + std::to_string(goal_xy.y()) +
                         ") is blocked at every allowed heading within the goal tolerance: at the goal cell, " +
                         why(goal_block, s);
        return result;
    }
    std::optional<GridHeuristic> grid_heuristic;
    if (s.grid_heuristic) {
        grid_heuristic.emplace(grid, res, goal_cells, start_cell, s, lattice->footprint_cells);
        if (!grid_heuristic->start_reachable()) {
            result.status = PlanStatus::goal_enclosed;
            result.message = "no path: no footprint-wide corridor connects the start to the goal (proved by the 2-D "
                             "pre-search, no lattice state expanded); the goal is walled off";
            return result;
        }
        problem.grid_heuristic = &*grid_heuristic;
    }

    const detail::SearchOutcome outcome = detail::search_lattice(problem);
    result.expansions = outcome.expansions;
    if (outcome.kind == detail::SearchOutcome::Kind::budget) {
        result.status = PlanStatus::budget_exhausted;
        result.message = "search budget exhausted: " + std::to_string(outcome.expansions) +
                         " states expanded (max_expansions) without reaching the goal";
        return result;
    }
    if (outcome.kind == detail::SearchOutcome::Kind::exhausted) {
        result.status = PlanStatus::goal_enclosed;
        result.message = "no path: the search expanded all " + std::to_string(outcome.expansions) +
                         " states reachable from the start without reaching the goal; the goal is walled off";
        return result;
    }
    std::size_t count = 1;
    for (const auto& step : outcome.steps) count += primitives.from(step.heading)[step.primitive].samples.size();
    result.poses.resize(static_cast<Eigen::Index>(count), 3);
    result.direction = Eigen::VectorXi::Zero(static_cast<Eigen::Index>(count));
    result.poses.row(0) << start_xy.x(), start_xy.y(), start_yaw;
    Eigen::Index i = 1;
    for (const auto& step : outcome.steps) {
        const MotionPrimitive& p = primitives.from(step.heading)[step.primitive];
        const Eigen::Vector2d base = position_of(map.geometry(), {step.row, step.col});
        const int direction = p.kind == MotionPrimitive::Kind::forward ? 1 : p.kind == MotionPrimitive::Kind::reverse ? -1 : 0;
        for (const Eigen::Vector3d& sample : p.samples) {
            result.poses.row(i) << base.x() + sample.x(), base.y() + sample.y(), wrap_angle(sample.z());
            result.direction(i++) = direction;
        }
        result.length += p.length;
    }
    result.cost = outcome.cost;
    result.status = PlanStatus::success;
    std::ostringstream message;
    message << "path of " << result.length << " m (cost " << result.cost << ") found after " << result.expansions
            << " expansions";
    result.message = message.str();
    return result;
}

}  // namespace hybridtrav
