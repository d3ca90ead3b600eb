"""Scoring cost maps against ground truth (the simulator's, or real labels)."""

from hybridtrav import lazy_exports

_EXPORTS = {name: "hybridtrav.evaluation.scoring"
            for name in ("GroundTruth", "LethalScore", "score_lethal", "path_crosses_lethal", "cell_centres")}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
