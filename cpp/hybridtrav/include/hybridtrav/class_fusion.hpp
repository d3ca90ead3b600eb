#pragma once
// Temporal fusion of per-cell class observations: decayed evidence for the two leading classes.
//
// Each cell keeps the decayed count of observations of its leading class (`best`), of one runner-up
// class (`second`) and of all its observations together (`total`). Every time the cell is observed
// all three are multiplied by `decay` (in (0, 1]; 1 = plain counts) and the observed class gains 1:
// - the leading or runner-up class: its evidence grows; the two swap when the runner-up overtakes
//   (strictly: on a tie the incumbent stays, so the map does not flicker);
// - a third class: it replaces the runner-up with evidence 1 (the old runner-up's evidence is dropped:
//   two slots are what the cell can afford to store, and a class that keeps coming back still wins).
// Cells that are not observed keep their evidence unchanged, so a cell that leaves the view keeps its
// class. The confidence of the fused class is best / total, the decayed fraction of observations that
// agree with it. With decay 0.9 the evidence saturates at 10, and a cell that saw grass for a long time
// switches to a new class after it has seen that class in 7 consecutive frames (grass 10 * 0.9^n against
// bush 10 * (1 - 0.9^n) crosses at n = 6.6), while one wrong frame among many changes nothing.
// Classes are stored as floats (NaN = none) because the evidence lives in GridMap layers, which move
// with the map.

#include <cmath>

namespace hybridtrav {

struct ClassEvidence {
    float best_class = NAN;    ///< raw class id of the leading class, NaN when the cell was never observed
    float best = 0.0f;         ///< its decayed evidence
    float second_class = NAN;  ///< raw class id of the runner-up, NaN when none
    float second = 0.0f;       ///< its decayed evidence
    float total = 0.0f;        ///< decayed count of all observations

    float confidence() const { return total > 0.0f ? best / total : NAN; }
};

/// Fold one observation of class `observed` into `evidence` (see the header comment).
inline void fuse_observation(ClassEvidence& e, float observed, float decay) {
    if (!(e.total > 0.0f) || std::isnan(e.best_class)) {  // first observation (or an empty, NaN cell)
        e = ClassEvidence{observed, 1.0f, NAN, 0.0f, 1.0f};
        return;
    }
    e.best *= decay;
    e.second = std::isnan(e.second_class) ? 0.0f : e.second * decay;
    e.total = e.total * decay + 1.0f;
    if (observed == e.best_class) {
        e.best += 1.0f;
        return;
    }
    if (observed == e.second_class) {
        e.second += 1.0f;
    } else {
        e.second_class = observed;
        e.second = 1.0f;
    }
    if (e.second > e.best) {
        const float c = e.best_class, w = e.best;
        e.best_class = e.second_class;
        e.best = e.second;
        e.second_class = c;
        e.second = w;
    }
}

}  // namespace hybridtrav
