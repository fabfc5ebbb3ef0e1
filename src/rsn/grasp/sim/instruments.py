"""The five instrument types of the grasping experiment, as procedural steel rigid bodies.

Each instrument is a compound of boxes in its own frame: ``x`` along the instrument (tip at
``+x``), ``y`` across it, ``z`` through its thickness, origin at the middle of its length. Sizes
follow common catalogue instruments (the paper gives none); masses follow from the box volumes
times the density of stainless steel, 7900 kg/m^3, and land near catalogue weights
(widths 9 mm scalpel, 22 mm retractor, 37 mm across the finger rings; 1.5-4 mm thick):

============== ===== ======= ========== =========================================
type           count length   mass      modelled as
============== ===== ======= ========== =========================================
retractor      2     210 mm  104 g      Army-Navy: flat bar, two wider blades
scalpel        5     150 mm  15 g       #3 handle + #10 blade (the lightest)
babcock        6     160 mm  37 g       rings, shanks, long slender jaws
scissors       8     170 mm  69 g       Mayo: rings, shanks, two wide blades
hemostat       10    140 mm  41 g       Kelly: rings, shanks, short jaws
============== ===== ======= ========== =========================================

Finger rings are solid plates (a ring's hole changes neither the contact with a 20 mm magnet
disc much nor the pile geometry); joints and curvature are left out.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

STEEL_DENSITY = 7900.0  # kg/m^3, AISI 410/420 martensitic stainless (magnetic)

# The paper's order ("Reactive Grasping Experiment") and counts on the mayo stand.
TYPES: tuple[str, ...] = ("retractor", "scalpel", "babcock", "scissors", "hemostat")
COUNTS: dict[str, int] = {"retractor": 2, "scalpel": 5, "babcock": 6, "scissors": 8, "hemostat": 10}


@dataclass(frozen=True)
class Shape:
    """One instrument type: boxes ``(centre_x, centre_y, length, width)`` of one thickness.

    Attributes
    ----------
    name : str
    boxes : tuple of (float, float, float, float)
        Box centre in the instrument frame and its full length and width, metres.
    thickness : float
        Full thickness (``z`` extent) of every box, metres.
    """

    name: str
    boxes: tuple[tuple[float, float, float, float], ...]
    thickness: float

    @property
    def mass(self) -> float:
        """Mass in kg (steel boxes)."""
        return STEEL_DENSITY * self.thickness * sum(lx * ly for _, _, lx, ly in self.boxes)

    @property
    def length(self) -> float:
        """Overall ``x`` extent in metres."""
        return float(np.ptp([b[0] + s * b[2] / 2 for b in self.boxes for s in (-1, 1)]))

    @property
    def width(self) -> float:
        """Overall ``y`` extent in metres."""
        return float(np.ptp([b[1] + s * b[3] / 2 for b in self.boxes for s in (-1, 1)]))


def _scissor_like(
    ring: float, shank: float, shank_width: float, jaw: float, jaw_width: float
) -> tuple[tuple[float, float, float, float], ...]:
    # Two finger rings side by side at -x, one shank pair, the jaws at +x; centred on x = 0.
    total = ring + shank + jaw
    x0 = -total / 2
    return (
        (x0 + ring / 2, -0.0095, ring, 0.018),
        (x0 + ring / 2, 0.0095, ring, 0.018),
        (x0 + ring + shank / 2, 0.0, shank, shank_width),
        (x0 + ring + shank + jaw / 2, 0.0, jaw, jaw_width),
    )


SHAPES: dict[str, Shape] = {
    "retractor": Shape(
        "retractor",
        ((0.0, 0.0, 0.150, 0.014), (-0.090, 0.0, 0.030, 0.022), (0.090, 0.0, 0.030, 0.018)),
        0.0040,
    ),
    "scalpel": Shape("scalpel", ((-0.020, 0.0, 0.110, 0.009), (0.055, 0.0, 0.040, 0.007)), 0.0015),
    "babcock": Shape("babcock", _scissor_like(0.024, 0.070, 0.007, 0.066, 0.005), 0.0028),
    "scissors": Shape("scissors", _scissor_like(0.026, 0.060, 0.010, 0.084, 0.014), 0.0032),
    "hemostat": Shape("hemostat", _scissor_like(0.024, 0.076, 0.008, 0.040, 0.006), 0.0030),
}


def mayo_set() -> list[str]:
    """The 31 instruments on the stand, as type names in the paper's order."""
    return [name for name in TYPES for _ in range(COUNTS[name])]
