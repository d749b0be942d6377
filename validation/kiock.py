"""The Kiock turbine cascade against surface Mach numbers measured in four wind tunnels.

Kiock, Lehthaus, Baines & Sieverding, ASME J. Eng. Gas Turbines Power 108 (1986) 277-284; data
and conditions in ../shared/validation/kiock (read from there, never copied). The blade comes
in as a coordinate case (the chord-frame points rotated clockwise by the 33.3 deg stagger into
the cascade frame, written in Selig order), pitch/chord 0.71, inlet angle +30 deg, isentropic
exit Mach 0.78, p01 = 100 kPa, T01 = 300 K; it then runs through the same pipeline as any case.

Reported: the mean absolute deviation of the computed isentropic surface Mach number from each
tunnel's data, per surface, for 0.05 <= x/C <= 0.95 (computed values interpolated in x/C at the
measured points). Floor (issue 4): 0.03, taken as the mean over the four tunnels on each
surface; the per-tunnel figures are printed (the tunnels' spread, 0.02-0.05 in Mach, is the
honest band of the data).

With the file's rounded trailing edge the inviscid solution has no Kutta point and does not
settle; --sharpen-from XC replaces the rounding by a wedge (see `sharpen`), a modelling choice
that changes the blade behind x/C = XC.

Run: .venv/bin/python validation/kiock.py [--level coarse|medium|fine] [--sharpen-from 0.985]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
KIOCK = REPO.parent / "shared" / "validation" / "kiock"
STAGGER_DEG = 33.3
PITCH = 0.71
TUNNELS = {"BS": "DFVLR Braunschweig", "GO": "DFVLR Goettingen", "OX": "Oxford", "RG": "VKI Rhode-St-Genese"}
X_RANGE = (0.05, 0.95)
FLOOR = 0.03
SMOOTHING = 1e-4  # [chord]: the digitised points carry 4 decimals and the digitiser's scatter


def rotate_to_cascade(points: np.ndarray, le: np.ndarray) -> np.ndarray:
    """Chord frame -> cascade frame: clockwise rotation by the stagger about the leading edge `le`."""
    t = np.radians(STAGGER_DEG)
    x, y = (points - le).T
    return np.column_stack([x * np.cos(t) + y * np.sin(t), -x * np.sin(t) + y * np.cos(t)])


def to_chord_fraction(xy: np.ndarray, le: np.ndarray) -> np.ndarray:
    """x/C = x cos(stagger) - y sin(stagger), cascade-frame points relative to the leading edge."""
    t = np.radians(STAGGER_DEG)
    return (xy[:, 0] - le[0]) * np.cos(t) - (xy[:, 1] - le[1]) * np.sin(t)


def read_measurements(path: Path) -> dict[str, np.ndarray]:
    """{'suction': (n, 2), 'pressure': (m, 2)} of x/C and isentropic Mach."""
    blocks, current = {}, None
    for line in path.read_text().splitlines():
        if line.startswith("#"):
            for name in ("suction", "pressure"):
                if name in line:
                    current = name
            continue
        if line.strip() and current:
            blocks.setdefault(current, []).append([float(v) for v in line.split()[:2]])
    return {k: np.array(v) for k, v in blocks.items()}


def sharpen(suction: np.ndarray, pressure: np.ndarray, cut: float) -> tuple[np.ndarray, np.ndarray]:
    """Replace the rounded trailing edge by a wedge (an inviscid Kutta point), a modelling option.

    Each surface is cut at x/C = cut and continued along its tangent there (from a quadratic fit
    to its points over the last 0.06 of chord before the cut) to where the two tangents meet.
    The blade then ends at that point, downstream of x/C = 1 by a few per cent.
    """
    ends = []
    for surface in (suction, pressure):
        near = (surface[:, 0] > cut - 0.06) & (surface[:, 0] <= cut)
        fit = np.polyfit(surface[near, 0], surface[near, 1], 2)
        ends.append((np.polyval(np.polyder(fit), cut), np.polyval(fit, cut)))
    (m_s, y_s), (m_p, y_p) = ends
    x_te = cut + (y_p - y_s) / (m_s - m_p)
    extension = np.linspace(cut, x_te, 6)[1:]
    out = []
    for surface, (m, y) in zip((suction, pressure), ends):
        kept = surface[surface[:, 0] <= cut]
        out.append(np.vstack([kept, np.column_stack([extension, y + m * (extension - cut)])]))
    out[1][-1] = out[0][-1]
    return out[0], out[1]


def write_case(directory: Path, sharpen_from: float | None = None, smoothing: float = 0.0) -> None:
    """The Kiock blade as a coordinate case (Selig order: TE, suction, LE, pressure, TE)."""
    suction = np.loadtxt(KIOCK / "suct_surface.dat")
    pressure = np.loadtxt(KIOCK / "press_surface.dat")
    if sharpen_from is not None:
        suction, pressure = sharpen(suction, pressure, sharpen_from)
    loop = rotate_to_cascade(np.vstack([suction[::-1], pressure[1:]]), suction[0])
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "blade.dat").write_text(
        "Kiock turbine cascade (cascade frame)\n" + "\n".join(f"{x:.8f} {y:.8f}" for x, y in loop) + "\n")
    (directory / "case.toml").write_text(f"""name = "Kiock"
description = "Kiock et al. (1986) turbine cascade, subsonic exit point"
[blade]
coordinates = "blade.dat"
smoothing = {smoothing}
[cascade]
pitch = {PITCH}
inlet_angle = 30.0
[flow]
exit_mach = 0.78
total_pressure = 100000.0
total_temperature = 300.0
gamma = 1.4
gas_constant = 287.0
""")


def computed_surfaces(out_dir: Path) -> dict[str, np.ndarray]:
    """{surface: (n, 3) of x, y, isentropic Mach} from the case's surface.csv."""
    from bladegen.compare import read_columns

    return {name: np.column_stack([c["x"], c["y"], c["mach_is"]]) for name, c in read_columns(out_dir / "surface.csv").items()}


def deviations(computed: dict, le: np.ndarray) -> dict:
    result = {}
    for tunnel in TUNNELS:
        data = read_measurements(KIOCK / f"kiock_experimental_{tunnel}.dat")
        for surface, measured in data.items():
            c = computed[surface]
            xc = to_chord_fraction(c[:, :2], le)
            order = np.argsort(xc)
            keep = (measured[:, 0] >= X_RANGE[0]) & (measured[:, 0] <= X_RANGE[1])
            model = np.interp(measured[keep, 0], xc[order], c[order, 2])
            result[(tunnel, surface)] = float(np.mean(np.abs(model - measured[keep, 1])))
    return result


def plot(computed: dict, le: np.ndarray, path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 5.5))
    markers = dict(zip(TUNNELS, "osd^"))
    for tunnel, label in TUNNELS.items():
        data = read_measurements(KIOCK / f"kiock_experimental_{tunnel}.dat")
        for surface, measured in data.items():
            ax.plot(measured[:, 0], measured[:, 1], markers[tunnel], mfc="none", ms=5,
                    color="tab:red" if surface == "suction" else "tab:blue",
                    label=f"{label}" if surface == "suction" else None)
    for surface, colour in (("suction", "tab:red"), ("pressure", "tab:blue")):
        c = computed[surface]
        xc = to_chord_fraction(c[:, :2], le)
        ax.plot(xc, c[:, 2], "-", color=colour, lw=1.8, label=f"bladegen Euler, {surface}")
    ax.axvspan(0, X_RANGE[0], color="0.9")
    ax.axvspan(X_RANGE[1], 1, color="0.9")
    ax.set_xlabel("x / C (chord frame)")
    ax.set_ylabel("isentropic surface Mach number")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def run(level: str, work: Path, sharpen_from: float | None = None, smoothing: float = 0.0) -> dict:
    """Build, mesh and solve the Kiock case under `work`; return the deviations and the summary."""
    from bladegen.case import load_case
    from bladegen.pipeline import design_stage, mesh_stage, solve_stage
    import json

    write_case(work / "Kiock", sharpen_from, smoothing)
    case = load_case(work / "Kiock")
    out = work / "Kiock" / "output"
    blade, design = design_stage(case, out)
    mesh, meshed = mesh_stage(case, blade, design, level, "tri", out)
    solve_stage(case, blade, meshed, "euler", level, mesh, out, progress=False)
    summary = json.loads((out / "summary.json").read_text())
    computed = computed_surfaces(out)
    le = np.zeros(2)  # the data's leading edge (0, 0.0638) in the chord frame, rotated about itself
    found = deviations(computed, le)
    return {"summary": summary, "deviations": found, "computed": computed, "le": le, "out": out}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--level", default="medium", choices=("coarse", "medium", "fine"))
    parser.add_argument("--out", default=str(REPO / "validation" / "output"))
    parser.add_argument("--smoothing", type=float, default=SMOOTHING, metavar="D",
                        help=f"RMS distance of the smoothing spline from the digitised points (default {SMOOTHING})")
    parser.add_argument("--sharpen-from", type=float, metavar="XC",
                        help="replace the rounded trailing edge by a wedge from x/C = XC on (see sharpen)")
    args = parser.parse_args()
    if not KIOCK.exists():
        print(f"skipped: {KIOCK} is absent (the Kiock data live in the team's shared folder)")
        return
    with tempfile.TemporaryDirectory() as tmp:
        r = run(args.level, Path(tmp), args.sharpen_from, args.smoothing)
        s = r["summary"]
        print(f"Kiock cascade, {args.level} mesh: {s['cells']} cells, converged {s['converged']} "
              f"({s['iterations']} iterations, {s['residual_drop']:.1f} orders, {s['wall_s']:.1f} s), "
              f"exit angle {s['exit_flow_angle_deg']:.2f} deg, loss {s['loss']:.4f}")
        print("mean |M_computed - M_measured| for 0.05 <= x/C <= 0.95:")
        per_surface = {}
        for surface in ("suction", "pressure"):
            values = [r["deviations"][(t, surface)] for t in TUNNELS]
            per_surface[surface] = float(np.mean(values))
            print(f"  {surface:9s} " + "  ".join(f"{t} {v:.4f}" for t, v in zip(TUNNELS, values))
                  + f"   mean {per_surface[surface]:.4f}")
        Path(args.out).mkdir(parents=True, exist_ok=True)
        variant = "" if args.sharpen_from is None else f"_sharp{args.sharpen_from:g}"
        png = Path(args.out) / f"kiock_{args.level}{variant}.png"
        plot(r["computed"], r["le"], png, f"Kiock cascade, M2is 0.78: bladegen Euler ({args.level}, "
             f"{s['cells']} cells) against four wind tunnels")
        print(f"plot: {png}")
    assert s["converged"], "the Kiock solution did not converge"
    for surface, value in per_surface.items():
        assert value <= FLOOR, f"{surface}: mean deviation {value:.4f} above the floor {FLOOR}"


if __name__ == "__main__":
    main()
