"""Obstacle layouts, the parasites of the coevolution: genome, validity, variation."""

from coevo.layouts.genome import Layout, LayoutConfig, load_layout
from coevo.layouts.operators import breed_layout, random_layout, random_segment, vary
from coevo.layouts.validity import (
    REASONS,
    check_layout,
    circle_centre,
    free_region,
    turning_radius,
)

__all__ = [
    "REASONS",
    "Layout",
    "LayoutConfig",
    "breed_layout",
    "check_layout",
    "circle_centre",
    "free_region",
    "load_layout",
    "random_layout",
    "random_segment",
    "turning_radius",
    "vary",
]
