"""blade.step and blade.iges from `bladegen design`, read back with gmsh's OpenCASCADE kernel.

Each curve of the file is evaluated at 1000 parameters and compared with bladegen's own surface
at the same parameter (the file keeps the B-spline's parametrisation): positions to 1e-9 axial
chords (gmsh.model.getValue), the curvature magnitude to 1e-6 relative at every point, or 1e-6 / b
where the surface is flatter than 1/b (an inflection has C = 0: no relative error there)
(gmsh.model.getCurvature, OCC's exact second-order curve properties; gmsh's getSecondDerivative
is a finite difference, 1e-6 inside and 1e-3 at the ends, so it cannot check this). The quartic segments and the coordinate blades'
quintic splines are exact (the differences are STEP's 12-digit rounding); the leading edge is a
C3 degree-7 fit within bladegen.bspline.LEADING_EDGE_TOLERANCE = 1e-11 chords.

STEP's 12 significant digits move a control point by up to eps = 5e-13 b, which moves the second
derivative of a degree-p span of length h by up to about p (p - 1) eps / h^2. A coordinate file's
quintic spline has spans down to 5e-5 b near the trailing edge (400 curvature-clustered points),
where that is 1e-4 / b: there the file cannot hold the curvature to 1e-6 and the test allows
ROUNDING_MARGIN times that bound (measured: at most 1.4 times p (p - 1) eps / h^2). The designed
blades' spans are 1/16 of the leading edge or longer, and they meet 1e-6 everywhere.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import CASES, cad_files, fresh_case

from bladegen.app.case import load_case
from bladegen.app.cli import EXIT_INPUT, EXIT_OK, main
from bladegen.polycurve import curvature_terms
from bladegen.section_builder import build_section

SAMPLES = 1000
POSITION_TOLERANCE = 1e-9  # axial chords
CURVATURE_TOLERANCE = 1e-6  # relative to max(|C|, 1/b)
STEP_ROUNDING = 5e-13  # half a unit in the 12th significant digit of coordinates of order 1
ROUNDING_MARGIN = 4.0


def references(section):
    """(parameter range, derivatives(t) -> (r, r', r'')) of every curve bladegen exports."""
    refs = []
    for surface in section.surfaces():
        if surface.spline_nodes is not None:  # designed: the leading edge in u, the spline in tau
            le = surface.leading_edge
            refs.append(((0.0, 1.0), lambda t, le=le: le.derivatives(t, 2)))
            refs.append(((1.0, float(surface.parts)), lambda t, s=surface: s.derivatives(t, 2)))
        else:  # coordinates: the loop spline in sigma = +-t
            sign = 1.0 if surface.breaks[-1] > surface.breaks[0] else -1.0
            lo, hi = sorted(sign * np.array([surface.breaks[0], surface.breaks[-1]]))

            def loop(t, surface=surface, sign=sign):
                d = surface.loop.derivatives(sign * np.asarray(t), 2)
                return [d[0], sign * d[1], d[2]]

            refs.append(((lo, hi), loop))
    return refs


def read_curves(path, unit="MM"):
    """Every curve of a CAD file at SAMPLES parameters (helpers.cad_files.read_curves)."""
    return cad_files.read_curves(path, SAMPLES, unit)


def curvature_allowance(section, lo, hi, t):
    """CURVATURE_TOLERANCE, or the STEP rounding bound p (p - 1) eps / h^2 of the knot span holding
    each parameter where that is larger (see the module docstring)."""
    curve = next(c.curve for c in section.cad_curves()
                 if abs(c.curve.knots[0] - lo) < 1e-9 and abs(c.curve.knots[-1] - hi) < 1e-9)
    span = np.diff(curve.knots)[np.clip(np.searchsorted(curve.knots, t) - 1, 0, curve.knots.size - 2)]
    p = curve.degree
    return np.maximum(CURVATURE_TOLERANCE, ROUNDING_MARGIN * p * (p - 1) * STEP_ROUNDING / span**2)


def compare(section, curves, scale=1.0):
    """Largest position error [chords] and largest ratio of the curvature error |dC| / max(|C|, 1/b)
    to its allowance (curvature_allowance) over the file's curves, each matched to the bladegen
    curve of the same parameter range and points."""
    refs = references(section)
    assert len(curves) == len(refs)
    worst_position, worst_curvature = 0.0, 0.0
    for _, (lo, hi), t, p, magnitude in curves:
        errors = []
        for (rlo, rhi), derivatives in refs:
            if abs(rlo - lo) < 1e-9 and abs(rhi - hi) < 1e-9:
                r = derivatives(t)
                errors.append((float(np.max(np.linalg.norm(p / scale - r[0], axis=1))), r))
        assert errors, f"no bladegen curve on [{lo}, {hi}]"
        position, r = min(errors, key=lambda e: e[0])
        ours = np.abs(curvature_terms(r[1], r[2], r[2])[0])
        relative = np.abs(magnitude * scale - ours) / np.maximum(ours, 1.0)
        worst_position = max(worst_position, position)
        worst_curvature = max(worst_curvature, float(np.max(relative / curvature_allowance(section, lo, hi, t))))
    return worst_position, worst_curvature


@pytest.mark.parametrize("name", ["A1", "A2", "B1", "B2", "A2_coordinates"])
def test_step_holds_bladegen_geometry(tmp_path, name):
    assert main(["--quiet", "design", str(CASES / name), "--out", str(tmp_path), "--no-plots"]) == EXIT_OK
    case = load_case(CASES / name)
    section = build_section(case.blade, case.name, case.source)
    curves, faces = read_curves(tmp_path / name / "blade.step")
    position, curvature = compare(section, curves)
    assert faces == 0  # the closed wire only
    assert position < POSITION_TOLERANCE
    assert curvature < 1.0


def test_iges_holds_the_same_curves(tmp_path):
    assert main(["--quiet", "design", str(CASES / "A2"), "--out", str(tmp_path), "--no-plots"]) == EXIT_OK
    case = load_case(CASES / "A2")
    section = build_section(case.blade, case.name, case.source)
    step, _ = read_curves(tmp_path / "A2" / "blade.step")
    iges, _ = read_curves(tmp_path / "A2" / "blade.iges")
    step_points = [c[3] for c in step]
    for _, _, _, p, _ in iges:  # the IGES reader may run a curve the other way round
        distance = min(min(np.max(np.linalg.norm(p - q, axis=1)), np.max(np.linalg.norm(p[::-1] - q, axis=1)))
                       for q in step_points)
        assert distance < POSITION_TOLERANCE
    assert len(iges) == len(step) == len(references(section))


def test_cad_table_scales_the_file(tmp_path):
    case_dir = fresh_case("A2", tmp_path / "A2")
    text = (case_dir / "case.toml").read_text()
    (case_dir / "case.toml").write_text(text + '\n[cad]\nunit = "m"\naxial_chord = 0.04\n')
    assert main(["--quiet", "design", str(case_dir), "--no-plots"]) == EXIT_OK
    case = load_case(case_dir)
    section = build_section(case.blade, case.name, case.source)
    curves, _ = read_curves(case_dir / "output" / "blade.step", unit="M")
    position, curvature = compare(section, curves, scale=0.04)
    assert position < POSITION_TOLERANCE and curvature < 1.0
    for name in ("blade.step", "blade.iges"):  # both files are in mm: a 40 mm axial chord
        in_mm, _ = read_curves(case_dir / "output" / name, unit="MM" if name.endswith("step") else "")
        assert abs(max(float(np.max(c[3][:, 0])) for c in in_mm) - 40.0) < 1e-9


def test_bad_cad_unit_is_one_message(tmp_path, capsys):
    case_dir = fresh_case("A2", tmp_path / "A2")
    (case_dir / "case.toml").write_text((case_dir / "case.toml").read_text() + '\n[cad]\nunit = "furlong"\n')
    assert main(["design", str(case_dir)]) == EXIT_INPUT
    err = capsys.readouterr().err
    assert "[cad] unit" in err or "cad.unit" in err
    assert "furlong" in err and "mm" in err
