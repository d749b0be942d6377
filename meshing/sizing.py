"""Cell-size field of the passage: the blade spacing grown linearly to a cap.

On the blade the size is the local spacing of the blade nodes h_b (so fine at the leading and
trailing edges and wherever the caller clustered the points). Away from the blade, at distance
d, gmsh's Extend field blends linearly,

    h(d) = h_b + (h_max - h_b) d / D    for d < D,    h(d) = h_max beyond,

with the cap h_max = size_max * S and the blend distance D = h_max / GROWTH, so the size grows
by about GROWTH per unit length whatever the level. The levels scale h_max so that the cell
count roughly doubles per level when the caller doubles the blade points (100 / 200 / 400 / 800
per surface); medium gives about 20k triangles for the paper's blades (b = 1, S ~ 1.15), finest
(1600 points, h_max 0.0060 S) about 300k, the mesh of a designer's final check (issue 25; A2:
13k / 24k / 43k / 85k / 295k cells from coarse to finest).
"""

from dataclasses import dataclass

from meshing.errors import MeshingError

GROWTH = 0.07
"""Size gradient dh/dd away from the blade [--]."""


@dataclass(frozen=True)
class Sizing:
    """Mesh-size parameters of one refinement level."""

    size_max: float
    """Cap on the cell size in the passage, as a fraction of the pitch [--]."""
    points_factor: float
    """Blade points per surface relative to the medium level (the caller's count) [--]."""

    def cap(self, pitch):
        """h_max [b]."""
        return self.size_max * pitch

    def blend_distance(self, pitch):
        """D = h_max / GROWTH [b]."""
        return self.cap(pitch) / GROWTH


LEVELS = {
    "coarse": Sizing(size_max=0.05, points_factor=0.5),
    "medium": Sizing(size_max=0.035, points_factor=1.0),
    "fine": Sizing(size_max=0.025, points_factor=2.0),
    "finer": Sizing(size_max=0.0165, points_factor=4.0),
    "finest": Sizing(size_max=0.0060, points_factor=8.0),
}
"""The refinement levels, coarsest first. finer's cap keeps the doubling of cells from fine;
finest's (2.75 times smaller) gives 3.5 times finer's cells, the ~300k cells of a final check."""
START_LEVEL = "start"
"""The first mesh of a grid-sequencing ladder (not a level a case chooses): a quarter of medium's
blade points and cells up to 0.07 pitch (A2: 7,274 cells against coarse's 13,218). A ladder to
medium from it was the cheapest of the starts tried (A2 at exit Mach 0.8 and 1.1): half the
points with caps of 0.07-0.1 pitch left 10-12k cells (the blade's spacing sets them), 0.2 of the
points or caps of 0.1 pitch left starts that did not converge at exit Mach 1.1."""
LADDER_LEVELS = {START_LEVEL: Sizing(size_max=0.07, points_factor=0.25), **LEVELS}
"""Every mesh a solve may be given: the start of a ladder and LEVELS, coarsest first."""
TRAILING_EDGE_UPSTREAM = 0.35
"""The trailing-edge region starts this far upstream of the trailing edge [b] (the pressure-side
shock reaches the neighbour's suction side about there on the paper's blades)..."""
TRAILING_EDGE_DOWNSTREAM = 0.65
"""...and ends this far downstream of it [b] (the reflected shock and the suction-side shock)."""
TRAILING_EDGE_BLEND = 0.15
"""Width over which the region's size blends back to the passage field [b]."""


@dataclass(frozen=True)
class TrailingEdgeRegion:
    """A fixed refinement region for the shocks of a transonic exit: the band
    x_te - TRAILING_EDGE_UPSTREAM <= x <= x_te + TRAILING_EDGE_DOWNSTREAM across the whole pitch
    (x_te the blade's largest x), where cells are no larger than ``factor`` h_max (gmsh Box field,
    combined with the blade field by Min; the size blends to the field outside over
    TRAILING_EDGE_BLEND). It holds the trailing-edge shocks, their reflection off the
    neighbour's suction side and the start of the wake."""

    factor: float
    """Cell size in the region over the level's cap h_max, 0 < factor <= 1 [--]."""

    def __post_init__(self):
        if not (isinstance(self.factor, (int, float)) and 0.0 < self.factor <= 1.0):
            raise MeshingError(f"trailing-edge refinement factor = {self.factor!r}: expected 0 < factor <= 1")


ELEMENTS = ("tri", "quad")
"""Element types: triangles, or quad-dominant by blossom recombination."""


def blade_points(level, medium_points):
    """Blade points per surface at `level` for `medium_points` at the medium level (rounded)."""
    return int(round(sizing(level).points_factor * medium_points))


def sizing(level):
    """Sizing of a named level (a key of LADDER_LEVELS: `start`, `coarse` ... `finest`)."""
    try:
        return LADDER_LEVELS[level]
    except (KeyError, TypeError):
        raise MeshingError(f"level = {level!r}: choose one of {', '.join(LEVELS)}") from None
