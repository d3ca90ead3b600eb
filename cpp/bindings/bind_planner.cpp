// Python binding of the state-lattice planner: settings, result (numpy poses), plan() without the GIL.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <tuple>

#include "bindings.hpp"
#include "hybridtrav/lattice_planner.hpp"

namespace hybridtrav::bindings {
namespace {

namespace py = pybind11;

const char* policy_name(UnknownPolicy p) {
    return p == UnknownPolicy::lethal ? "lethal" : p == UnknownPolicy::ignore ? "ignore" : "fixed_cost";
}

constexpr const char* kSettingsDoc = R"doc(Settings of LatticePlanner (SI units, radians).

LatticePlannerSettings(**fields) starts from the defaults and sets the named fields; an unknown
name is a TypeError, a bad value a ValueError (raised by validate() and by LatticePlanner()).
unknown_policy is "lethal", "ignore" or "fixed_cost".)doc";

constexpr const char* kPlanDoc = R"doc(Plan on layer `cost_layer` of `grid_map` from start=(x, y, yaw) to goal=(x, y).

goal_yaw (radians) is optional; without it any heading reaches the goal. Returns a PlanResult
whose status says why when no path was found. ValueError for a start or goal outside the map, a
non-finite pose, or cost values that are infinite or outside [0, 1] (NaN = unknown is fine);
KeyError for a missing layer. The search runs without the GIL.)doc";

void bind_settings(py::module_& m) {
    py::class_<LatticePlannerSettings> cls(m, "LatticePlannerSettings", kSettingsDoc);
    cls.def(py::init([](const py::kwargs& fields) {
        py::object settings = py::cast(LatticePlannerSettings{});
        for (const auto& [key, value] : fields) {
            const auto name = key.cast<std::string>();
            if (name.empty() || name[0] == '_' || !py::hasattr(settings, name.c_str()) || name == "validate") {
                throw py::type_error("LatticePlannerSettings has no field '" + name + "'");
            }
            settings.attr(name.c_str()) = value;
        }
        return settings.cast<LatticePlannerSettings>();
    }));
#define HYBRIDTRAV_FIELD(name) cls.def_readwrite(#name, &LatticePlannerSettings::name)
    HYBRIDTRAV_FIELD(footprint_length);
    HYBRIDTRAV_FIELD(footprint_width);
    HYBRIDTRAV_FIELD(min_turning_radius);
    HYBRIDTRAV_FIELD(yaw_bins);
    HYBRIDTRAV_FIELD(step_length);
    HYBRIDTRAV_FIELD(allow_reverse);
    HYBRIDTRAV_FIELD(reverse_penalty);
    HYBRIDTRAV_FIELD(allow_in_place_rotation);
    HYBRIDTRAV_FIELD(rotation_cost);
    HYBRIDTRAV_FIELD(cost_weight);
    HYBRIDTRAV_FIELD(unknown_cost);
    HYBRIDTRAV_FIELD(max_unknown_fraction);
    HYBRIDTRAV_FIELD(lethal_cost);
    HYBRIDTRAV_FIELD(max_expansions);
    HYBRIDTRAV_FIELD(goal_tolerance_xy);
    HYBRIDTRAV_FIELD(goal_tolerance_yaw);
    HYBRIDTRAV_FIELD(grid_heuristic);
    HYBRIDTRAV_FIELD(heuristic_weight);
#undef HYBRIDTRAV_FIELD
    cls.def_property("unknown_policy", [](const LatticePlannerSettings& s) { return policy_name(s.unknown_policy); },
                     [](LatticePlannerSettings& s, const std::string& name) {
                         s.unknown_policy = unknown_policy_from_name(name);
                     })
        .def("validate", &LatticePlannerSettings::validate, "ValueError naming the first bad field.");
}

void bind_result(py::module_& m) {
    py::class_<PlanResult>(m, "PlanResult", "What LatticePlanner.plan found: the path, or why there is none.")
        .def_property_readonly("status", [](const PlanResult& r) { return plan_status_name(r.status); },
                               "'success', 'start_blocked', 'goal_blocked', 'goal_enclosed' or 'budget_exhausted'.")
        .def_property_readonly("block_reason", [](const PlanResult& r) { return block_reason_name(r.block_reason); },
                               "For start/goal_blocked: 'lethal_cell', 'off_map', 'unknown_cell' or "
                               "'unknown_fraction'; else 'none'.")
        .def_readonly("message", &PlanResult::message)
        .def_property_readonly("poses", [](const PlanResult& r) { return Eigen::MatrixX3d(r.poses); },
                               "(N, 3) float64 poses (x, y, yaw); N = 0 without a path.")
        .def_property_readonly("direction", [](const PlanResult& r) { return Eigen::VectorXi(r.direction); },
                               "(N,) int: +1 forward, -1 reverse, 0 turning in place (and the start).")
        .def_readonly("length", &PlanResult::length, "m driven")
        .def_readonly("cost", &PlanResult::cost)
        .def_readonly("expansions", &PlanResult::expansions)
        .def_property_readonly("ok", &PlanResult::ok)
        .def("__repr__", [](const PlanResult& r) {
            return "PlanResult(status='" + std::string(plan_status_name(r.status)) + "', poses=" +
                   std::to_string(r.poses.rows()) + ", length=" + std::to_string(r.length) + ", cost=" +
                   std::to_string(r.cost) + ", expansions=" + std::to_string(r.expansions) + ")";
        });
}

}  // namespace

void bind_planner(py::module_& m) {
    bind_settings(m);
    bind_result(m);
    py::class_<LatticePlanner>(m, "LatticePlanner",
                               "State-lattice planner over (x, y, yaw) with the robot's oriented footprint.")
        .def(py::init<const LatticePlannerSettings&>(), py::arg("settings"))
        .def_property_readonly("settings", &LatticePlanner::settings)
        .def("plan", [](const LatticePlanner& planner, const GridMap& map, const std::string& cost_layer,
                        std::tuple<double, double, double> start, std::pair<double, double> goal,
                        std::optional<double> goal_yaw) {
            if (!map.has_layer(cost_layer)) throw py::key_error("GridMap has no layer '" + cost_layer + "' to plan on");
            const Eigen::Vector3d s(std::get<0>(start), std::get<1>(start), std::get<2>(start));
            const Eigen::Vector2d g(goal.first, goal.second);
            py::gil_scoped_release release;
            return planner.plan(map, cost_layer, s, g, goal_yaw);
        }, py::arg("grid_map"), py::arg("cost_layer"), py::arg("start"), py::arg("goal"),
           py::arg("goal_yaw") = py::none(), kPlanDoc);
}

}  // namespace hybridtrav::bindings
