// Python binding of the geometric uncertainty and the risk fusion (hybridtrav._core). The public
// wrappers are hybridtrav.geometry.traversability.geometric_uncertainty and
// hybridtrav.semantics.risk.RiskFusion; this layer converts arguments only.
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.hpp"
#include "hybridtrav/geometric_uncertainty.hpp"
#include "hybridtrav/risk_fusion.hpp"

namespace py = pybind11;

namespace hybridtrav::bindings {

void bind_risk(py::module_& m) {
    py::enum_<LethalEvent>(m, "LethalEvent", "Which event geometric_lethal_probability is the probability of.")
        .value("filter_windows", LethalEvent::kFilterWindows)
        .value("definition", LethalEvent::kDefinition);
    m.def("compute_geometric_uncertainty", [](GridMap& map, const GeometricConfig& geometry, double bounds_sigma_factor,
                                              LethalEvent lethal_event, double step_ground_share) {
        GeometricUncertaintyConfig config;
        config.geometry = geometry;
        config.bounds_sigma_factor = bounds_sigma_factor;
        config.lethal_event = lethal_event;
        config.step_ground_share = step_ground_share;
        py::gil_scoped_release release;
        compute_geometric_uncertainty(map, config);
    }, py::arg("grid_map"), py::arg("config"), py::arg("bounds_sigma_factor") = 2.0, py::kw_only(),
       py::arg("lethal_event") = LethalEvent::kFilterWindows, py::arg("step_ground_share") = 1.0,
       "Write slope/roughness/step exceedance probabilities, geometric_lethal_probability and "
       "geometric_safe_cost (see geometric_uncertainty.hpp).");
    m.def("exceed_probability", &exceed_probability, py::arg("mean"), py::arg("sd"), py::arg("limit"),
          "P(x > limit) for x ~ N(mean, sd^2); sd = 0: a hard threshold.");
    m.def("compute_risk", [](GridMap& map, const GridMap& evidence, const std::vector<int>& class_ids,
                             const std::vector<double>& class_costs, const std::vector<double>& prior,
                             double prior_strength, double cvar_alpha, double semantic_weight, double lethal,
                             const std::vector<double>& slope_bin_edges,
                             const std::vector<std::vector<double>>& slope_priors,
                             const std::vector<std::vector<double>>& confusion) {
        RiskFusionConfig config{class_ids, class_costs, prior, prior_strength, cvar_alpha,
                                semantic_weight, lethal, slope_bin_edges, slope_priors, confusion};
        py::gil_scoped_release release;
        compute_risk(map, evidence, config);
    }, py::arg("grid_map"), py::arg("evidence"), py::arg("class_ids"), py::arg("class_costs"), py::arg("prior"),
       py::kw_only(), py::arg("prior_strength") = 1.0, py::arg("cvar_alpha") = 0.9, py::arg("semantic_weight") = 0.5,
       py::arg("lethal") = 1.0, py::arg("slope_bin_edges") = std::vector<double>{},
       py::arg("slope_priors") = std::vector<std::vector<double>>{},
       py::arg("confusion") = std::vector<std::vector<double>>{},
       "Write traversable_probability, expected_cost, risk_cost, semantic_expected_cost, semantic_cost_std "
       "(see risk_fusion.hpp).");
}

}  // namespace hybridtrav::bindings
