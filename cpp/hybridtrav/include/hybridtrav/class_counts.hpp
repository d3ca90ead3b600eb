#pragma once
// Decayed per-class observation counts of a cell: the pseudo-counts of a Dirichlet over its class.
//
// Each counted class k (every raw id with a cost) has one GridMap layer `semantic_count_<id>`, so the
// counts move with the map and new cells start unknown (NaN, read as 0). An observation of the cell
// with class probabilities q (one-hot for a class mask, the network's softmax otherwise) does
//     c_k <- decay * c_k + q_k        for every counted k,
// the same decay as the top-2 evidence of class_fusion.hpp: with a one-hot mask the count of the
// leading class equals that fusion's `best` evidence bit for bit (same float operations), and the
// sum of the counts is its `total`. Counts saturate at 1 / (1 - decay) per class. What the counts
// mean (posterior with a prior, expected cost, CVaR) is in risk_fusion.hpp.

#include <string>

namespace hybridtrav {

inline std::string class_count_layer(int raw_id) { return "semantic_count_" + std::to_string(raw_id); }

/// c <- decay * c + q, with an unknown (NaN) count read as 0.
inline float decayed_count(float count, float decay, float q) {
    float c = count == count ? count : 0.0f;
    c *= decay;
    c += q;
    return c;
}

}  // namespace hybridtrav
