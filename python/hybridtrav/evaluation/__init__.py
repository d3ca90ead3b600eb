"""Scoring cost maps against ground truth (the simulator's, or real labels)."""

from hybridtrav import lazy_exports

_EXPORTS = {"hybridtrav.evaluation.scoring": "GroundTruth LethalScore score_lethal path_crosses_lethal cell_centres"}
__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
