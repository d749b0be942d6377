"""Newton's method on the whole coupled system: every station's three equations together with
ue = ue_inv + D m (XFOIL's simultaneous solution, Drela 1989).

As in XFOIL the edge speed is carried as an unknown too, with the linear equation
r_ue = ue - ue_inv - D m = 0, so the start may be inconsistent (the march's ue_inv with its m);
eliminating it, Delta ue = D Delta m - r_ue, leaves the 3N unknowns (c3, theta, m):
  [J_c3, J_theta, J_dstar / ue + J_u D] Delta = -R + J_u r_ue,   J_u = J_ue - J_dstar m / ue^2,
with delta* = m / ue. The matrix is block lower triangular (each station's rows read its own and
its upstream station) plus J_u D, and is solved through that structure (block_system).

Jacobian: the residual's derivatives with respect to each station's (c3, theta, delta*, ue) by
complex step (closures/select.py) in one compiled evaluation (Coupling.jacobian, compiled_jacobian): the closures
of every station with each variable perturbed, then the rows with either their own or their
upstream station's closures perturbed (a row depends on those two only); the rows joining the
trailing edges are differentiated by hand. The chain rule to the unknowns (c3, theta, m):
d/dm_j = d/d delta*_j / ue_j + (d/d ue - d/d delta* m / ue^2) D.
Transition and the station kinds, and the stagnation point's place (the zero of the total speed
between the first stations; xi follows it), are held while Newton converges and found again
when its steps fall below DETECT (under a HYSTERESIS, at most MAX_KIND_UPDATES times: they damp
the to and fro of transition while the state is far from a solution); a stagnation point that
reaches a first station moves the layout to its new panel (relocated). The answer is the case's,
not the path's (check_solution): a solution of the held kinds and layout is tested for its
stations (those of its own stagnation point's panel or node) and, without the hysteresis, for
its transition points (every laminar station's N below N_crit, N_crit reached within the
transition interval: equations.transition_fraction's w not held at 1); what fails moves and
Newton goes on; a two-cycle of transition leaves the solution flagged not converged. A step is
scaled down so that no theta, delta*, ue or S changes by more than MAX_CHANGE of itself and no N
by more than MAX_DN.
Converged when the scaled step changes no theta, delta*, S by more than tolerance of itself and
no N by more than 100 x tolerance, with the station kinds unchanged and passing that test.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from solver.boundary_layer.transition.en import envelope_rate, interval_rate
from solver.boundary_layer.turbulent.lag_entrainment import CTRCEX, CTRCON

from .block_system import Buffers, NewtonSystem
from .compiled_jacobian import jacobian as compiled_jacobian
from .equations import Frozen, junction_derivatives
from .layout import WAKE as WAKE_BRANCH
from .layout import build_layout, contour_arc, placement
from .stations import LAMINAR, TURBULENT, WAKE, evaluate

STEP = 1e-30
"""Complex-step size of the Jacobian."""
MAX_CHANGE = 0.5
"""Largest relative change of theta, delta*, ue or S in one scaled step (halved on a cycle, below)."""
CYCLE_PERIODS = 4
"""A step whose theta is within CYCLE_TOLERANCE of that of one of the last CYCLE_PERIODS steps, with
the change still above DETECT, is a cycle of Newton's scaled steps: the step cap is halved (NACA
0012 at Re 3e5 and 2 deg, with the trailing-edge speed of XFOIL's condition, cycled with period 3
between the lower side's last turbulent stations, reattaching at x 0.98, for 120 iterations;
halved once, converged in 50; measured)."""
CYCLE_TOLERANCE = 1e-3
RETRY_CAPS = (MAX_CHANGE, MAX_CHANGE / 2)
"""Step caps of the retries of a Newton solution that failed (iterate_with_retry), each from the
march's start: B1_round_te (Euler coupling, coarse, Re 8e5, Tu 1 %) cycled with period 2 at the
wake's second station behind the base region's closure with MAX_CHANGE after a change of its
design by 6e-17, and converged from the same start with 0.25 and 0.35 to the same Y, 0.030350
(measured)."""
MIN_CHANGE = 0.0625
"""The smallest step cap the halving leaves."""
MAX_DN = 2.0
"""Largest change of the amplification factor N in one scaled step."""
DETECT = 0.1
"""Transition is found again once a Newton step changes nothing by more than this. With the
transition point continuous inside its interval (equations.transition_fraction), 0.1 needs 774
Newton iterations over the 24 XFOIL cases of validation/coupled_xfoil.py against 907 with 0.01,
with the same CD and transition points to the digits printed; all converge with either."""
STAGNATION_TOLERANCE = 1e-4
"""The stagnation point has settled when it moves less than this fraction of the span between
the first stations."""
RELOCATE = 0.05
"""Fraction of the span between the two first stations."""
MAX_ADVANCE = 2
"""Stations transition may move downstream per update (the extrapolated N is a guess)."""
HYSTERESIS = 0.05
"""While Newton converges a turbulent station turns laminar only where N stays this far below
N_crit (no flip-flop); a solution is tested without it (iterate)."""
HK_FLOOR = 1.06
"""Smallest kinematic shape factor a Newton step leaves on the blade (above the closures' HK_MIN)."""
HK_FLOOR_WAKE = 1.0001
"""The same in the wake (above HK_MIN_WAKE)."""
MAX_KIND_UPDATES = 12
"""After this many changes of transition the kinds are held until Newton has converged; then only
the test without hysteresis moves them (iterate)."""
MAX_TESTED_MOVES = 12
"""Most moves of transition or of the stations by the checks of a solution (check_solution) before
it is flagged not converged."""


@dataclass
class Iterate:
    """The unknowns and what they imply (mutable inside the iteration only)."""

    c3: np.ndarray
    theta: np.ndarray
    mass: np.ndarray
    ue: np.ndarray
    """Edge speed over V1 (incompressible)."""
    kind: np.ndarray


@dataclass(frozen=True)
class NewtonReport:
    converged: bool
    iterations: int
    change: float
    """The last step's largest relative change."""
    residual: float
    """RMS of the last residual."""
    message: str


class Coupling:
    """The pieces the iteration needs: layout, edge map, gas, N_crit."""

    def __init__(self, panels, contour, layout, gas, n_crit, te_gap, edge_speed, v2):
        self.panels, self.contour = panels, contour
        self.layout, self.gas, self.n_crit, self.te_gap = layout, gas, n_crit, te_gap
        self.edge_speed = edge_speed
        self.buffers = Buffers()
        """The Newton systems' large arrays (block_system.Buffers)."""
        """ue_c(ue/V2) and its derivative: the edge velocity the closures see (compressibility)."""
        self.v2 = v2
        self.moved = 0
        """Direction of the last relocation (+1 towards the upper side): an unsettled move never
        goes straight back."""

    def set_xi(self, xi):
        """xi, and the speed relation of the first stations for it: ue_f = ue_s xi_f / xi_s with the
        second station s (Hiemenz flow, ue ~ xi, behind the stagnation point). The stagnation point
        itself follows the speeds of D there (stagnation_arc), between Newton's solutions."""
        lay = self.layout
        self.ue_inv = lay.ue_inviscid.copy()
        self.influence = lay.influence.copy()
        for f in lay.first:
            ratio = xi[f] / xi[f + 1]
            self.ue_inv[f] = ratio * lay.ue_inviscid[f + 1]
            self.influence[f] = ratio * lay.influence[f + 1]
        return xi

    def speed_residual(self, it: Iterate):
        """r_ue = ue - ue_inv - D m (the first stations' rows from set_xi)."""
        return it.ue - self.ue_inv - self.influence @ it.mass

    def stagnation_speeds(self, it: Iterate):
        """The speeds ue_inv + D m at the first lower and upper stations (signed: negative when the
        stagnation point lies beyond the station)."""
        lay = self.layout
        lo, up = lay.first
        ue = lay.ue_inviscid + lay.influence @ it.mass
        return float(ue[lo]), float(ue[up])

    def stagnation_arc(self, it: Iterate) -> float:
        """Arc length of the stagnation point where the signed speed (stagnation_speeds) changes
        sign between the two first stations (linear interpolation); it may lie beyond them."""
        lay = self.layout
        lo, up = lay.first
        arc = contour_arc(self.panels.nodes)
        a, b = arc[lay.node[lo]], arc[lay.node[up]]
        ul, uu = self.stagnation_speeds(it)
        w = ul / (ul + uu) if ul + uu > 0.0 else 0.5
        return float(a + w * (b - a))

    def xi(self, it: Iterate):
        """xi with the stagnation point at stagnation_arc, limited to the span between the first
        stations (beyond them the layout moves, relocated)."""
        lay = self.layout
        lo, up = lay.first
        arc = contour_arc(self.panels.nodes)
        a, b = arc[lay.node[lo]], arc[lay.node[up]]
        s0 = min(max(self.stagnation_arc(it), a + 0.02 * (b - a)), b - 0.02 * (b - a))
        shift = s0 - lay.s0
        xi = lay.xi.copy()
        xi[lay.branch == 0] += shift
        xi[lay.branch != 0] -= shift
        return self.set_xi(xi)

    def frozen(self, kind, xi):
        return Frozen(self.layout, xi, kind, self.n_crit, self.gas, self.te_gap)

    def state(self, it: Iterate):
        ue_c, due_c = self.edge_speed(it.ue / self.v2)
        return it.ue, ue_c, due_c / self.v2, it.mass / it.ue

    def transition(self, it: Iterate, xi, ue_c, dstar, hysteresis: float = HYSTERESIS,
                   advance: int = MAX_ADVANCE) -> np.ndarray:
        """Station kinds from the current state: per blade side, laminar up to the first interval
        where N reaches N_crit (N of the iterate's laminar stations; at the iterate's transition
        interval its own amplification equation at w = 1, so a station turns laminar exactly where
        the continuous transition point of the equations passes it), turbulent from its end;
        transition at the last interval if N_crit is not reached. Beyond the laminar stations of
        the iterate the state is turbulent and its laminar amplification rate means nothing, so N
        is extrapolated there with the rate of the last laminar station, at most MAX_ADVANCE
        stations per update; a station that turns laminar gets that N and the shape factor of the
        last laminar station. ``hysteresis``: how far below N_crit N must stay for a turbulent
        station to turn laminar (HYSTERESIS; 0 to test a solution); ``advance``: the stations
        transition may move downstream (MAX_ADVANCE; 1 to test a solution)."""
        lay = self.layout
        kind = np.where(lay.branch == WAKE_BRANCH, WAKE, TURBULENT)
        lam = evaluate(xi, it.theta, dstar, ue_c, 0.0 * xi, np.full(xi.size, LAMINAR), self.gas)
        rate = envelope_rate(lam.hk, lam.theta, lam.rt)
        for b in (0, 1):
            ids = np.flatnonzero(lay.branch == b)
            kind[ids[0]] = LAMINAR
            last = ids[0]
            for k in range(ids.size - 1):
                i, j = ids[k], ids[k + 1]
                if it.kind[i] == LAMINAR:
                    last = i
                if it.kind[j] == LAMINAR:     # its own amplification equation
                    grown = it.c3[j]
                elif last == i:               # the transition interval's: w = 1 (equations)
                    grown = it.c3[i] + interval_rate(rate[i], rate[j], it.c3[i], self.n_crit, it.theta[i],
                                                     it.theta[j], self.n_crit) * (xi[j] - xi[i])
                else:
                    grown = it.c3[last] + rate[last] * (xi[j] - xi[last])
                margin = hysteresis if it.kind[j] != LAMINAR else 0.0
                if grown >= self.n_crit - margin or j == ids[-1]:
                    break
                kind[j] = LAMINAR
                if it.kind[j] != LAMINAR:
                    it.c3[j] = grown
                    it.mass[j] = dstar[last] / it.theta[last] * it.theta[j] * it.ue[j]
                    if j - last >= advance:
                        break
        return kind

    def start_turbulent(self, it: Iterate, stations, xi, ue_c, dstar):
        """S at stations that just turned turbulent: the transition value of their own state."""
        if stations.size == 0:
            return
        probe = evaluate(xi[stations], it.theta[stations], dstar[stations], ue_c[stations], 0.0 * xi[stations],
                         np.full(stations.size, TURBULENT), self.gas)
        it.c3[stations] = CTRCON * np.exp(-CTRCEX / (probe.hk - 1.0)) * probe.cq

    def jacobian(self, frozen, c3, theta, dstar, ue_c):
        """(R (N,3), dR/d(own station) (N,3,4), dR/d(upstream station) (N,3,4)) by complex step: the
        closures of every station in 5 copies, copy q < 4 with the station's variable q perturbed
        and copy 4 unperturbed, then the rows (equations.station_rows) in 8 copies, the own stations
        perturbed (upstream unperturbed) and the other way round; compiled station by station
        (solver.interaction.compiled_jacobian)."""
        return compiled_jacobian(frozen, c3, theta, dstar, ue_c, STEP)

    def assemble(self, frozen, it: Iterate):
        """The Newton system (block_system.NewtonSystem) in the unknowns (c3, theta, m) of each
        station and its right-hand side: (system, R (3N,), rhs (3N,), r_ue, ue, delta*)."""
        lay = self.layout
        ue, ue_c, due_c, dstar = self.state(it)
        with np.errstate(all="ignore"):
            r, own, up = self.jacobian(frozen, it.c3, it.theta, dstar, ue_c)
        n = it.theta.size
        (w0, lo, up_te), d = junction_derivatives(frozen, it.c3, it.theta)
        own[w0] = 0.0
        own[w0, :, :3] = d[:, 0, :]
        stations = np.arange(n)
        has = lay.previous >= 0
        rows = np.concatenate([stations[has], [w0, w0]])
        cols = np.concatenate([lay.previous[has], [lo, up_te]])
        blocks = np.concatenate([own, up[has], np.zeros((2, 3, 4))])
        blocks[-2, :, :3], blocks[-1, :, :3] = d[:, 1, :], d[:, 2, :]
        where = np.concatenate([stations, cols])
        u, m = ue[where], it.mass[where]
        local = np.concatenate([blocks[:, :, :2], blocks[:, :, 2:3] / u[:, None, None]], axis=2)
        speed_blocks = blocks[:, :, 3] * due_c[where][:, None] - blocks[:, :, 2] * (m / u**2)[:, None]
        speed = self.buffers.take("speed", (n, 3, n))
        speed.fill(0.0)
        speed[stations, :, stations] = speed_blocks[:n]
        np.add.at(speed, (rows, slice(None), cols), speed_blocks[n:])
        system = NewtonSystem(local[:n], local[n:], rows, cols, speed.reshape(3 * n, n), self.influence, self.buffers)
        r_ue = self.speed_residual(it)
        r = r.reshape(-1)
        return system, r, r - system.speed @ r_ue, r_ue, ue, dstar

    def step(self, it: Iterate, xi, max_change: float = MAX_CHANGE):
        """One Newton step in place, scaled to move nothing by more than ``max_change`` of itself
        (MAX_CHANGE); returns (largest relative change, RMS residual, new xi)."""
        n = it.theta.size
        frozen = self.frozen(it.kind, xi)
        system, r, rhs, r_ue, ue, dstar = self.assemble(frozen, it)
        if not np.all(np.isfinite(rhs)) or not system.finite():
            raise FloatingPointError("the boundary-layer equations are not finite at the current iterate")
        dc3, dth, dm = system.solve(-rhs).reshape(n, 3).T
        due = self.influence @ dm - r_ue
        dds = dm / ue - it.mass * due / ue**2
        lam = it.kind == LAMINAR
        change = np.concatenate([np.abs(dth / it.theta), np.abs(dds / dstar), np.abs(due / ue),
                                 np.abs(dc3[~lam] / it.c3[~lam])])
        big = float(change.max())
        dn = float(np.abs(dc3[lam]).max()) if lam.any() else 0.0
        rlx = min(1.0, max_change / max(big, 1e-300), MAX_DN / max(dn, 1e-300))
        it.c3 = it.c3 + rlx * dc3
        it.theta = it.theta + rlx * dth
        it.mass = it.mass + rlx * dm
        it.ue = it.ue + rlx * due
        it.c3[lam] = np.maximum(it.c3[lam], 0.0)
        it.c3[~lam] = np.maximum(it.c3[~lam], 1e-6)
        ue_new, ue_c, _, ds_new = self.state(it)
        if np.any(ue_new <= 0.0):
            raise FloatingPointError(f"the edge speed became negative at {int((ue_new <= 0).sum())} station(s)")
        h_min = self.shape_floor(ue_c)
        low = ds_new < h_min * it.theta
        it.mass[low] = h_min[low] * it.theta[low] * ue_new[low]
        scaled = max(rlx * big, rlx * dn / 100.0)
        return scaled, float(np.sqrt(np.mean(np.concatenate([r, r_ue]) ** 2))), xi

    def shape_floor(self, ue_c):
        """Smallest H of each station: the H whose kinematic shape factor is HK_FLOOR (wake:
        HK_FLOOR_WAKE), H = Hk (1 + 0.113 Me^2) + 0.290 Me^2 (closures.compressible). Stated in Hk
        because the closures clip Hk at HK_MIN (stations.py): a floor in H below that clip (H 1.06
        is Hk 1.018 at Me 0.32) leaves a station whose delta* no longer moves its closures, and
        Newton's step there (the H term of the momentum equation alone) asks for a negative
        delta* every step (A2 at +5 deg incidence: one suction station held on the floor for all
        120 iterations, measured)."""
        msq = self.gas.state(ue_c)[0]
        hk = np.where(self.layout.branch == WAKE_BRANCH, HK_FLOOR_WAKE, HK_FLOOR)
        return hk * (1.0 + 0.113 * msq) + 0.290 * msq

    def update_kinds(self, it: Iterate, xi, hysteresis: float = HYSTERESIS, advance: int = MAX_ADVANCE) -> bool:
        """Find transition again (transition()); True when a station changed kind."""
        _, ue_c, _, dstar = self.state(it)
        kind = self.transition(it, xi, ue_c, dstar, hysteresis, advance)
        newly = np.flatnonzero((kind == TURBULENT) & (it.kind == LAMINAR))
        changed = bool(np.any(kind != it.kind))
        it.kind = kind
        self.start_turbulent(it, newly, xi, ue_c, it.mass / it.ue)
        return changed


def moved_transition(coupling: Coupling, before: np.ndarray, after: np.ndarray) -> str:
    """Where transition moved, per side whose kinds changed: 'lower side x 0.963 -> 0.968' (x of
    the first turbulent station)."""
    lay = coupling.layout
    moves = []
    for b, name in ((0, "lower"), (1, "upper")):
        ids = np.flatnonzero(lay.branch == b)
        if np.array_equal(before[ids], after[ids]):
            continue
        first = [ids[np.argmax(kind[ids] != LAMINAR)] for kind in (before, after)]
        moves.append(f"{name} side x {lay.x[first[0]]:.3f} -> {lay.x[first[1]]:.3f}")
    return ", ".join(moves)


def lay_nodes(coupling: Coupling) -> np.ndarray:
    return coupling.panels.nodes


def relocated(coupling: Coupling, it: Iterate, settled: bool) -> tuple[Coupling, Iterate] | None:
    """When the stagnation point has come within RELOCATE of the span between the first stations
    of a first station once Newton has settled, or the speed of D there has reversed (the
    stagnation point lies beyond it: it moves to the middle of the next panel; at once, unless
    that undoes the last move), the layout
    for its new place and the iterate mapped onto it (XFOIL STMOVE): stations keep the values of
    their node; a node that changed sides, or carried no station, takes those of its neighbour
    downstream with ue ~ xi. None when the layout stands."""
    lay = coupling.layout
    lo, up = lay.first
    ul, uu = coupling.stagnation_speeds(it)
    arc = contour_arc(coupling.panels.nodes)
    direction = 1 if uu <= 0.0 else (-1 if ul <= 0.0 else 0)
    if not settled and (direction == 0 or direction == -coupling.moved):
        return None
    if direction == 1:     # beyond the first upper station: onto the middle of its next panel
        s_new = 0.5 * (arc[lay.node[up]] + arc[lay.node[up] + 1])
    elif direction == -1:
        s_new = 0.5 * (arc[lay.node[lo]] + arc[lay.node[lo] - 1])
    else:
        w = ul / (ul + uu)
        if not settled or RELOCATE <= w <= 1.0 - RELOCATE:
            return None
        s_new = coupling.stagnation_arc(it)
    if placement(coupling.panels.nodes, s_new) == lay.place:
        return None
    return remapped(coupling, it, s_new, direction)


def station_set(place: tuple[int, float]) -> tuple[int, str]:
    """What a placement (layout.placement) puts the stations on: the node the stagnation point
    sits on, or the panel it lies inside (two placements with the same set differ only in xi's
    origin, which the iteration sets itself: Coupling.xi)."""
    k0, w = place
    return (k0 + 1, "node") if w == 1.0 else (k0, "node" if w == 0.0 else "panel")


def placed(coupling: Coupling, it: Iterate) -> tuple[Coupling, Iterate] | None:
    """The layout of the iterate's own stagnation point (stagnation_arc) and the iterate on it, where
    its stations differ from the current layout's (station_set), else None: a solution is tested
    with this, so that the panel its stagnation point lies on, not the path, sets the stations
    (relocated's window RELOCATE leaves a layout standing on either of two neighbouring sets)."""
    s_new = coupling.stagnation_arc(it)
    if station_set(placement(coupling.panels.nodes, s_new)) == station_set(coupling.layout.place):
        return None
    return remapped(coupling, it, s_new, 0)


def remapped(coupling: Coupling, it: Iterate, s_new: float, direction: int) -> tuple[Coupling, Iterate]:
    """The layout with the stagnation point at arc length s_new and the iterate mapped onto it
    (relocated's docstring); ``direction``: the move's, remembered (Coupling.moved)."""
    old = coupling.layout
    new = build_layout(coupling.panels, coupling.contour, s_new)
    n = new.xi.size
    c3, theta, mass, ue = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    kind = np.zeros(n, dtype=it.kind.dtype)
    by_node = {(int(old.node[i]), int(old.branch[i])): i for i in range(old.node.size) if old.branch[i] != WAKE_BRANCH}
    old_wake = np.flatnonzero(old.branch == WAKE_BRANCH)
    new_wake = np.flatnonzero(new.branch == WAKE_BRANCH)
    source = np.full(n, -1)
    source[new_wake] = old_wake
    for i in range(n):
        if new.branch[i] != WAKE_BRANCH:
            source[i] = by_node.get((int(new.node[i]), int(new.branch[i])), -1)
    mapped = source >= 0
    c3[mapped], theta[mapped], mass[mapped] = it.c3[source[mapped]], it.theta[source[mapped]], it.mass[source[mapped]]
    ue[mapped], kind[mapped] = it.ue[source[mapped]], it.kind[source[mapped]]
    for i in np.flatnonzero(~mapped)[::-1]:      # the first stations of a branch: from downstream
        j = i + 1
        ue[i] = ue[j] * new.xi[i] / new.xi[j]
        theta[i], c3[i], kind[i] = theta[j], 0.0, LAMINAR
        mass[i] = mass[j] / ue[j] * ue[i]
    fresh = Coupling(coupling.panels, coupling.contour, new, coupling.gas, coupling.n_crit, coupling.te_gap,
                     coupling.edge_speed, coupling.v2)
    fresh.moved = direction
    return fresh, Iterate(c3=c3, theta=theta, mass=mass, ue=ue, kind=kind)


@dataclass
class Checks:
    """What the tests of Newton's solutions (check_solution) have met in one iterate(): the (stations,
    kinds) that failed the layout test and the transition test, and the stations kept after a
    two-cycle of layouts."""

    layouts: set = field(default_factory=set)
    kinds: set = field(default_factory=set)
    kept: tuple[int, str] | None = None


@dataclass(frozen=True)
class Verdict:
    passed: bool
    failure: str = ""
    """Why the solution is flagged not converged (empty: it moved and Newton goes on)."""
    moved: tuple[Coupling, Iterate] | None = None
    """The new layout and the iterate on it, when the layout moved."""


def check_solution(coupling: Coupling, it: Iterate, xi, checks: Checks) -> Verdict:
    """Test one solution of Newton's with its kinds and layout held, path-free: first its layout
    (placed: the stations of its own stagnation point's panel or node), then its transition points
    (Coupling.transition without hysteresis, moves of one station: N < N_crit at every laminar
    station and N_crit reached inside the transition interval). What fails moves (the iterate's
    kinds in place, or a new layout in Verdict.moved). A two-cycle of layouts (the stagnation point
    a hair from AT_NODE of a node: inside the panel with the node's stations, nearer the node with
    the panel's; or a panel's solution that relocated moves back) keeps the node's stations, the
    same of the pair whichever came first, and one relocated leaves standing (the stagnation point
    well inside the two panels around the node); a two-cycle of transition, of layouts without a
    node, or more than MAX_TESTED_MOVES moves fail."""
    key = (station_set(coupling.layout.place), it.kind.tobytes())
    moved = None if key[0] == checks.kept else placed(coupling, it)
    if moved is not None and key in checks.layouts:
        new = station_set(moved[0].layout.place)
        checks.kept = next((s for s in (key[0], new) if s[1] == "node"), None)
        if checks.kept is None:
            return Verdict(False, f"the stagnation point's stations move to and fro (panel {key[0][0]} -> panel "
                                  f"{new[0]}): no solution has its stagnation point on the panel its stations are "
                                  f"laid out for")
        if checks.kept == key[0]:
            moved = None
    if moved is None:
        before = it.kind.copy()
        if not coupling.update_kinds(it, xi, hysteresis=0.0, advance=1):
            return Verdict(True)
        if key in checks.kinds:
            return Verdict(False, f"transition moves to and fro ({moved_transition(coupling, before, it.kind)}): no "
                                  f"solution has N reach N_crit inside its transition interval")
        checks.kinds.add(key)
    else:
        checks.layouts.add(key)
    if len(checks.layouts) + len(checks.kinds) > MAX_TESTED_MOVES:
        return Verdict(False, f"{MAX_TESTED_MOVES} moves of transition or the stations after Newton had converged, "
                              f"and no solution passes their tests")
    return Verdict(False, moved=moved)


def iterate(coupling: Coupling, it: Iterate, max_iterations: int, tolerance: float, max_change: float = MAX_CHANGE):
    """Newton until converged or max_iterations: (NewtonReport, xi, coupling, iterate), the last
    two new when the stagnation point moved to another panel (relocated). The station
    kinds are held while Newton converges (its steps below DETECT) and then found again, under
    HYSTERESIS and at most MAX_KIND_UPDATES times; the solution is converged when a step below
    tolerance leaves them unchanged and it passes check_solution (its layout that of its own
    stagnation point, its transition points where N reaches N_crit, without hysteresis); what
    fails moves and Newton goes on, or the iteration ends flagged (a two-cycle). A layout the check
    moved to that relocated leaves before its own solution is a two-cycle too: the iteration goes
    back to the solution it left, whose stations are then kept (A2 at exit Mach 0.8, coupled with
    the Euler solver: node 76's solution has its stagnation point inside panel 75, whose layout
    relocated moves back to node 76 at the first step; 12 iterations a solution otherwise). The scaled steps
    start with the cap ``max_change``; a cycle of them halves it (CYCLE_PERIODS)."""
    xi = coupling.xi(it)
    change, rms = np.inf, np.inf
    updates, checks, left = 0, Checks(), None
    cap, recent = max_change, []
    for k in range(1, max_iterations + 1):
        try:
            change, rms, xi = coupling.step(it, xi, cap)
        except (FloatingPointError, np.linalg.LinAlgError) as error:
            return NewtonReport(False, k, change, rms, f"the Newton iteration failed at step {k}: {error}"), xi, coupling, it
        if not np.all(np.isfinite(it.theta)) or not np.all(np.isfinite(it.mass)):
            return NewtonReport(False, k, change, rms, f"the Newton iteration diverged at step {k}"), xi, coupling, it
        if change >= DETECT and any(np.max(np.abs(it.theta / old - 1.0)) < CYCLE_TOLERANCE for old in recent):
            cap, recent = max(0.5 * cap, MIN_CHANGE), []
        elif change >= DETECT:
            recent = (recent + [it.theta.copy()])[-CYCLE_PERIODS:]
        moved = relocated(coupling, it, settled=change < DETECT)
        if moved is not None and left is not None:   # the layout a check moved to has no solution of its own:
            coupling, it, xi = left                   # back to the solution it was moved from, whose stations
            checks.kept, left = station_set(coupling.layout.place), None   # stand (a two-cycle, check_solution)
            recent = []
            continue
        if moved is not None:
            coupling, it = moved
            xi = coupling.xi(it)
            recent = []
            continue
        if change < DETECT:
            changed = updates < MAX_KIND_UPDATES and coupling.update_kinds(it, xi)
            updates += changed
            new_xi = coupling.xi(it)
            lo, up = coupling.layout.first
            shifted = abs(new_xi[lo] - xi[lo]) > STAGNATION_TOLERANCE * (xi[lo] + xi[up])
            xi = new_xi
            changed = changed or shifted
            if change < tolerance and not changed:
                verdict = check_solution(coupling, it, xi, checks)
                if verdict.passed:
                    return NewtonReport(True, k, change, rms, f"converged in {k} Newton iterations"), xi, coupling, it
                if verdict.failure:
                    return NewtonReport(False, k, change, rms, f"not converged in {k} Newton iterations: "
                                                               f"{verdict.failure}"), xi, coupling, it
                left = None
                if verdict.moved is not None:
                    left = coupling, it, xi
                    coupling, it = verdict.moved
                    xi = coupling.xi(it)
                    recent = []
    return NewtonReport(False, max_iterations, change, rms,
                        f"not converged in {max_iterations} Newton iterations (last relative change {change:.2e})"), xi, coupling, it


def iterate_with_retry(coupling: Coupling, start: Iterate, fresh_start: Callable[[Coupling], Iterate], max_iterations: int,
                       tolerance: float, start_is_fresh: bool = True):
    """iterate() from ``start`` with the full step cap; where that fails (diverged, stopped, or
    cycling on to max_iterations), again from ``fresh_start(coupling)`` (solve.initial_iterate)
    with each cap of RETRY_CAPS in turn until one converges, the first of them (the full cap again)
    skipped when ``start`` was that start already (``start_is_fresh``). The panel and the Euler
    couplings both solve their layers through this. Returns iterate's (report, xi, coupling,
    iterate) of the last solve, whose message names the cap and the first solve's failure when it
    was a retry."""
    result = iterate(coupling, start, max_iterations, tolerance)
    first = result[0]
    for cap in RETRY_CAPS[1:] if start_is_fresh else RETRY_CAPS:
        if result[0].converged:
            break
        result = iterate(coupling, fresh_start(coupling), max_iterations, tolerance, cap)
        result = (replace(result[0], message=f"{result[0].message} (retried from the start with the step cap {cap:g}: "
                                             f"the first solve {first.message.replace('the Newton iteration ', '')})"),
                  *result[1:])
    return result
