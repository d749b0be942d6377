"""How the fit follows a circular nose on A1, A2 and B2: the curvature near the nose.

    PYTHONPATH=. .venv/bin/python validation/fit_nose_curvature.py [A1 A2 B2] [--out DIR]

Each blade's nose file (tests/helpers/real_blade.py: a circle of radius RADIUS grafted tangent to
both surfaces, the rounded trailing edge r = 0.01 b, 404 points in mm given to 1e-5 mm, as
tests/bladegen/fit/test_fit_round_nose.py builds B2's) is fitted by `bladegen fit`'s engine
(bladegen.fit.fit_blade, the tolerance 1e-4 b, the node count left to it). Per blade it prints the
file's curvature jump where the circle leaves each surface (from 1 / RADIUS to the blade's), the
fit's nose curvature 2 / (delta^2 cos beta_c) against 1 / RADIUS, each surface's largest deviation
and where, and whether the round-nose term nu w^(3/2) or the shoulder mu w^(5/2) / (w0 + w)^2
(bladegen.leading_edge; A1 and A2, whose circle leaves the surfaces with a jump of curvature) was
kept, the nose then held to the points' circle (bladegen.fit.nose); the largest |C| along the first
SPIKE_SPAN of arc on each side against the circle's (a spike: far above it), and whether |C| falls
from the front without a turn until below half the circle's; and it draws
`nose_curvature_<blade>.png`: the file's and the fit's curvature against x near the nose, and the
normal deviations of the points against the arc length s of their feet on the fit.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.append(str(REPO / "tests"))  # after the packages: tests/solver would shadow solver

from helpers.real_blade import ORIGIN_MM, grafted_nose, real_blade_points, write_real_case  # noqa: E402 - after sys.path.insert

from bladegen.app.case import load_case  # noqa: E402 - after sys.path.insert
from bladegen.app.fitting import blade_points  # noqa: E402 - after sys.path.insert
from bladegen.app.run.pipeline import case_section  # noqa: E402 - after sys.path.insert
from bladegen.fit import fit_blade  # noqa: E402 - after sys.path.insert
from bladegen.fit.model import slope_sign_changes  # noqa: E402 - after sys.path.insert
from bladegen.pyplot import plt  # noqa: E402 - after sys.path.insert

RADIUS = 0.008  # [b] the grafted circle's
NEAR = 0.05  # [b] the x range drawn from the nose
SPIKE_SPAN = 0.01  # [b] the arc length from the front over which the curvature is checked for a spike
SURFACES = ("suction", "pressure")


def fit_frame(blade, result) -> tuple[float, np.ndarray]:
    """(scale, shift) taking the blade's frame to the fit's, p_fit = scale p + shift: the file's
    points (in mm) are scaled to its axial chord and moved to put its leading-edge point, where
    the file is split, at the origin; found from the extents of the file's points in both frames."""
    file = (real_blade_points(blade, decimals=5, le_radius=RADIUS) - ORIGIN_MM) / 50.0
    fitted = np.vstack([np.vstack([result.points[name], result.excluded[name]]) for name in SURFACES])
    scale = float(np.ptp(fitted[:, 0]) / np.ptp(file[:, 0]))
    return scale, np.min(fitted, axis=0) - scale * np.min(file, axis=0)


def file_curvature(surface, foot: float, arc: np.ndarray, scale: float, shift: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(x, signed curvature [1/b]) in the fit's frame of the file's curve on one side: the circle's
    `arc` points (those of this side of the file's leading-edge point), then the blade after the foot."""
    tau = np.linspace(foot, 1.5, 400)
    x, curvature = scale * surface.point(tau)[:, 0] + shift[0], surface.geometry(tau)["curvature"] / scale
    arc = scale * arc + shift
    split = int(np.argmin(np.linalg.norm(arc, axis=1)))  # the file's leading-edge point, the fit's origin
    on_circle = arc[split:, 0] if surface.name == "suction" else arc[:split + 1, 0][::-1]
    return (np.concatenate([on_circle, x]),
            np.concatenate([np.full(on_circle.size, np.sign(curvature[0]) / (scale * RADIUS)), curvature]))


def nose_spike(surface) -> tuple[float, bool]:
    """(largest |C| [1/b] along the first SPIKE_SPAN of arc of `surface`, whether |C| falls from the
    front without a turn until below half its value there)."""
    tau = np.linspace(0.0, 1.5, 6001)
    curvature = np.abs(surface.geometry(tau[surface.arc_length(tau) <= SPIKE_SPAN])["curvature"])
    below = np.nonzero(curvature < 0.5 * curvature[0])[0]
    falls = below.size > 0 and bool(np.all(np.diff(curvature[:below[0] + 1]) <= 0.0))
    return float(np.max(curvature)), falls


def study(name: str, out: Path) -> None:
    source = load_case(REPO / "cases" / name)
    blade = case_section(source)
    arc, *feet = grafted_nose(blade, RADIUS)
    feet = dict(zip(SURFACES, feet))
    with tempfile.TemporaryDirectory() as tmp:
        case = load_case(write_real_case(Path(tmp) / f"{name}_nose", blade, source.blade.cascade, decimals=5,
                                         le_radius=RADIUS))
        points = blade_points(case)
    cpu = time.process_time()
    result = fit_blade(points)
    cpu = time.process_time() - cpu
    scale, shift = fit_frame(blade, result)
    nose = abs(float(result.surfaces["pressure"].geometry(np.array([0.0]))["curvature"][0]))
    circle = scale * RADIUS  # the nose radius in the fit's unit, the file's axial chord
    print(f"{name} with a circular nose of radius {RADIUS} b ({circle:.5f} of the file's axial chord, the fit's unit): "
          f"fit {cpu:.1f} s CPU; nose curvature {nose:.1f} against {1 / RADIUS:.0f} ({100 * (nose * RADIUS - 1):+.1f} %) "
          f"and {1 / circle:.1f} ({100 * (nose * circle - 1):+.1f} %); beta_c = {result.construction_angle:.3f} deg, "
          f"delta = {result.root_thickness:.5f}")
    figure, axes = plt.subplots(2, 2, figsize=(12, 8))
    for k, name_s in enumerate(SURFACES):
        surface, fitted = getattr(blade, name_s), result.surfaces[name_s]
        joined = float(surface.geometry(np.array([feet[name_s]]))["curvature"][0]) / scale  # the fit's frame
        q = result.surface(name_s).quality
        nu = result.surface(name_s).three_halves_thickness
        shoulder = result.surface(name_s).shoulder
        round_nose = "not kept" if nu is None else f"nu = {nu:.4g}"
        if shoulder is not None:
            round_nose += f", shoulder mu = {shoulder[0]:.4g}, w0 = {shoulder[1]:.3g} b"
        run = result.surface(name_s).circle_width
        if run is not None:
            round_nose += f", the circle's run wc = {run:.4g} b"
        peak, falls = nose_spike(fitted)
        print(f"  {name_s}: the circle leaves the surface at x = {scale * surface.point(np.array([feet[name_s]]))[0, 0] + shift[0]:.4f} b, "
              f"curvature {np.sign(joined) / circle:.1f} -> {joined:.1f} 1/b (jump {1 / circle - abs(joined):.0f}); "
              f"fit {fitted.nodes.shape[0]} nodes, max deviation {q.max_deviation:.2e} b at x = {q.max_at[0]:.4f}, "
              f"s = {q.max_at[2]:.4f}; round nose {round_nose}; largest |C| within {SPIKE_SPAN} b of the front "
              f"{peak:.1f} ({100 * (peak * circle - 1):+.1f} % of the circle's), "
              f"{'falling from the front' if falls else 'not falling from the front'}; slope-of-curvature sign changes "
              f"{slope_sign_changes(fitted)} along the surface, {q.slope_sign_changes['fit']} from P1 (the paper's check), "
              f"RMS {q.rms_deviation:.3e} b")
        x, curvature = file_curvature(surface, feet[name_s], arc, scale, shift)
        axes[0, k].plot(x, curvature, "k-", lw=2, label=f"file (circle r = {RADIUS} b, then {name})")
        tau = np.linspace(0.0, 1.5, 600)
        axes[0, k].plot(fitted.point(tau)[:, 0], fitted.geometry(tau)["curvature"], label="fit")
        axes[0, k].set(xlim=(-0.002, NEAR), xlabel="x [b]", ylabel="curvature [1/b]", title=f"{name} {name_s}: curvature")
        s = fitted.arc_length(result.feet[name_s].tau)
        near = s < NEAR
        axes[1, k].plot(s[near], 1e4 * result.feet[name_s].distance[near], "o-", ms=3, label="fit")
        for bound in (-1.0, 1.0):
            axes[1, k].axhline(bound, color="r", lw=0.6)
        axes[1, k].set(xlabel="s of the foot on the fit [b]", ylabel="normal deviation [1e-4 b]",
                       title=f"{name} {name_s}: deviations (tolerance 1e-4 b in red)")
        for axis in axes[:, k]:
            axis.legend(fontsize=8)
    figure.tight_layout()
    path = out / f"nose_curvature_{name}.png"
    figure.savefig(path, dpi=90)
    plt.close(figure)
    print(f"  wrote {path}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("blades", nargs="*", choices=("A1", "A2", "B1", "B2"),
                        help="the blades to study (default: A1 A2 B2)")
    parser.add_argument("--out", type=Path, default=Path("."))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for name in args.blades or ("A1", "A2", "B2"):  # argparse checks a list default against choices whole
        study(name, args.out)


if __name__ == "__main__":
    main()
