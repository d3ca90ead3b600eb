"""Algorithm 1 of the seed paper: map cells -> camera pixels -> class -> cost, with occlusion and fusion.

``SemanticProjector`` wraps the C++ projector (``hybridtrav._core.SemanticProjectorCore``): it builds
the 256-entry cost and no-update tables from the ontology and the cost table, accepts class-id masks
(uint8 raw ids, the fast path) or colour masks (RGB in the ontology's colours), and checks the
transform. ``project_into`` keeps the per-cell class evidence across frames on the projector's own
grid, moved with the map. See docs/projection.md for the frames, the occlusion test and the fusion rule.
"""

from __future__ import annotations

from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field

from hybridtrav._core import PinholeCamera, ProjectionStats, SemanticProjectorCore
from hybridtrav.config.loading import shipped_config
from hybridtrav.layers import ELEVATION, SEMANTIC_MAP_LAYERS
from hybridtrav.semantics import ontology as default_ontology
from hybridtrav.semantics.costs import SemanticCostTable, load_semantic_costs

__all__ = ["SemanticProjector", "SemanticProjectorConfig", "DEFAULT_CONFIG_PATH"]

DEFAULT_CONFIG_PATH = shipped_config("projection", "default.yaml")


class SemanticProjectorConfig(BaseModel):
    """Settings of the projector (defaults in ``config/projection/default.yaml``)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    elevation_layer: str = Field(ELEVATION, min_length=1)
    min_depth: float = Field(0.3, gt=0)
    occlusion: bool = True
    depth_margin: float = Field(0.1, ge=0)
    min_grazing_sine: float = Field(0.05, gt=0, le=1)
    evidence_decay: float = Field(0.9, gt=0, le=1)
    class_counts: bool = Field(False, description="keep decayed per-class counts (risk fusion needs them)")

    @classmethod
    def from_yaml(cls, path: str | Path) -> "SemanticProjectorConfig":
        """Load a config YAML; unknown keys and bad values raise ``ValueError`` (pydantic)."""
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"projector config not found: {path}")
        return cls(**(yaml.safe_load(path.read_text()) or {}))


class SemanticProjector:
    """Project a GridMap into a semantic mask and fuse per-cell classes (Algorithm 1, improved).

    ``SemanticProjector(camera, ontology=None, cost_table=None, config=None)``: ``camera`` is a
    ``PinholeCamera`` at the MASK's resolution (use ``camera.scaled(w, h)`` for a resized mask);
    ``ontology`` defaults to ``hybridtrav.semantics.ontology``; ``cost_table`` is a ``SemanticCostTable``, a
    path to a cost YAML or None (the shipped table); ``config`` a ``SemanticProjectorConfig`` or None.
    ``update(grid_map, class_mask, T_camera_map)`` writes the layers named in ``output_layers``.
    """

    output_layers: tuple[str, ...] = tuple(SemanticProjectorCore.output_layers)
    map_layers: tuple[str, ...] = SEMANTIC_MAP_LAYERS  # what project_into hands to the map

    def __init__(
        self,
        camera: PinholeCamera,
        ontology: ModuleType | None = None,
        cost_table: SemanticCostTable | str | Path | None = None,
        config: SemanticProjectorConfig | None = None,
    ) -> None:
        if not isinstance(camera, PinholeCamera):
            raise TypeError(f"camera must be a hybridtrav.PinholeCamera, got {type(camera).__name__}")
        self.ontology = ontology or default_ontology
        if cost_table is None or isinstance(cost_table, (str, Path)):
            cost_table = load_semantic_costs(cost_table, ontology=self.ontology)
        if not isinstance(cost_table, SemanticCostTable):
            raise TypeError(f"cost_table must be a SemanticCostTable, a path or None, got {type(cost_table).__name__}")
        self.cost_table = cost_table
        self.config = config or SemanticProjectorConfig()
        self._core = SemanticProjectorCore(
            camera, cost_table.cost_lookup(), cost_table.no_update_mask(), **self.config.model_dump()
        )
        self.evidence: Any = None  # the GridMap holding the class evidence of project_into, created on first use

    @property
    def camera(self) -> PinholeCamera:
        """The camera (at mask resolution)."""
        return self._core.camera

    @property
    def depth_buffer(self) -> np.ndarray:
        """(H, W) float32 z-buffer of the last update (camera z, metres; inf where nothing was drawn)."""
        return self._core.depth_buffer

    def class_ids(self, class_mask: Any) -> np.ndarray:
        """The mask as (H, W) uint8 raw ids: integer masks are range-checked, (H, W, 3) uint8 colour
        masks are converted through the ontology's colours; anything else raises TypeError/ValueError."""
        mask = np.asarray(class_mask)
        if mask.ndim == 3:
            if mask.shape[2] != 3 or mask.dtype != np.uint8:
                raise ValueError(f"a colour mask must be (H, W, 3) uint8, got shape {mask.shape} dtype {mask.dtype}")
            return np.ascontiguousarray(self.ontology.colors_to_raw(mask))
        if mask.ndim != 2:
            raise ValueError(f"class_mask must be (H, W) raw ids or (H, W, 3) RGB, got shape {mask.shape}")
        if mask.dtype == np.bool_ or not np.issubdtype(mask.dtype, np.integer):
            raise TypeError(f"class_mask must hold integer raw class ids (uint8), got dtype {mask.dtype}")
        if mask.dtype != np.uint8:
            if mask.size and (mask.min() < 0 or mask.max() > 255):
                raise ValueError(f"class ids must lie in [0, 255], got [{mask.min()}, {mask.max()}]")
            mask = mask.astype(np.uint8)
        return np.ascontiguousarray(mask)

    def update(self, grid_map: Any, class_mask: Any, T_camera_map: Any) -> ProjectionStats:
        """Project ``grid_map`` into ``class_mask`` seen from ``T_camera_map`` (4x4, map -> camera optical
        frame: compose T_camera_body @ T_body_map, eq. 2) and fuse the classes into the map's layers.

        Raises ValueError for a mask whose size differs from the camera's, class ids with no cost and
        no no-update entry, a missing elevation layer or a non-rigid transform; TypeError for a
        non-integer mask. Nothing is written when it raises. Returns the cell counts of the update.
        """
        ids = self.class_ids(class_mask)
        camera = self.camera
        if ids.shape != (camera.height, camera.width):
            raise ValueError(
                f"class_mask is {ids.shape[1]} x {ids.shape[0]} (width x height) but the camera images are "
                f"{camera.width} x {camera.height}; resize the mask or use camera.scaled()"
            )
        return self._core.update(grid_map, ids, np.asarray(T_camera_map, dtype=np.float64))

    @property
    def counted_classes(self) -> list[int]:
        """Raw ids with a count layer (ascending; empty unless ``config.class_counts``)."""
        return list(self._core.counted_classes)

    @property
    def count_layers(self) -> list[str]:
        """The ``semantic_count_<id>`` layers of ``counted_classes``, in the same order."""
        return list(self._core.count_layers)

    def update_probabilities(self, grid_map: Any, probabilities: Any, channel_ids: Any, T_camera_map: Any) -> ProjectionStats:
        """As ``update`` from (H, W, K) float32 class probabilities, channel j = raw id ``channel_ids[j]``
        (softmax of a network, one-hot of a mask). Needs ``config.class_counts``. Every pixel must hold
        finite probabilities in [0, 1] summing to 1 (ValueError naming the pixel otherwise); the counts
        gain the renormalised probabilities of the classes with a cost, and the class layers follow the
        counts (class = largest count, confidence = its share of all counts)."""
        if not self.config.class_counts:
            raise ValueError("update_probabilities needs a projector with class_counts: true (risk fusion mode)")
        probabilities = np.asarray(probabilities)
        if probabilities.dtype != np.float32:
            raise TypeError(f"class probabilities must be float32, got dtype {probabilities.dtype}")
        channel_ids = [int(i) for i in np.asarray(channel_ids).ravel()]
        camera = self.camera
        if probabilities.ndim != 3 or probabilities.shape[:2] != (camera.height, camera.width) \
                or probabilities.shape[2] != len(channel_ids):
            raise ValueError(
                f"class probabilities must be (height, width, channels) = ({camera.height}, {camera.width}, "
                f"{len(channel_ids)}) for this camera and {len(channel_ids)} channel ids, got {probabilities.shape}"
            )
        return self._core.update_probabilities(grid_map, np.ascontiguousarray(probabilities), channel_ids,
                                               np.asarray(T_camera_map, dtype=np.float64))

    def project_into(self, grid_map: Any, class_mask: Any = None, T_camera_map: Any = None, *,
                     probabilities: Any = None, channel_ids: Any = None) -> ProjectionStats | None:
        """Fuse ``class_mask`` or ``probabilities`` (with their ``channel_ids``; when given) into the
        evidence kept across frames, and write ``map_layers`` into ``grid_map``.

        The evidence lives on the projector's own grid, moved with ``grid_map`` and given its elevation;
        hand it to a projector for another camera with ``other.evidence = self.evidence``.
        """
        self.evidence = empty_evidence_like(grid_map, self.evidence)
        layer = self.config.elevation_layer
        if layer not in self.evidence:
            self.evidence.add_layer(layer)
        self.evidence[layer] = grid_map[layer]
        if probabilities is not None:
            stats = self.update_probabilities(self.evidence, probabilities, channel_ids, T_camera_map)
        else:
            stats = None if class_mask is None else self.update(self.evidence, class_mask, T_camera_map)
        for name in self.map_layers:
            if name not in grid_map:
                grid_map.add_layer(name)
            grid_map[name] = self.evidence[name]
        return stats


def empty_evidence_like(grid_map: Any, evidence: Any = None) -> Any:
    """``evidence`` moved to ``grid_map``'s centre, or a new one (unknown cells) when it has another shape."""
    from hybridtrav import GridMap

    if evidence is None or evidence.shape != grid_map.shape:
        evidence = GridMap(length=grid_map.length, resolution=grid_map.resolution, center=grid_map.center)
        for name in SEMANTIC_MAP_LAYERS:
            evidence.add_layer(name)
    evidence.move_to(*grid_map.center)
    return evidence
