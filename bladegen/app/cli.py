"""The bladegen command line.

Exit codes: 0 success; 1 unexpected internal error; 2 bad input (case file, geometry that cannot
be built or meshed, unknown option); 3 a flow solution did not converge; 4 `check` found a failed
geometric check; 130 interrupted.

Outputs: a case's outputs go to CASE_DIR/output; with ``--out ROOT`` they go to
ROOT/<name of the case directory> instead, for every command alike (so several cases in one run
never share a folder, and a case's ``name`` is never used as a path).
"""

from __future__ import annotations

import argparse
import signal
import sys
import threading
from pathlib import Path
from typing import TYPE_CHECKING

from bladegen.errors import CaseError, LeadingEdgeError, ThroatError
from bladegen.fit import DEFAULT_TOLERANCE
from meshing.errors import MeshingError
from meshing.sizing import ELEMENTS, LEVELS
from solver.solvers import SOLVERS

from bladegen.app.run.pictures import ALL_PLOTS, KEY_PLOTS_ONLY, NO_PLOTS, Plots

if TYPE_CHECKING:
    from bladegen.geometry_report import GeometryReport

    from .case import Case
    from bladegen.app.run.summary import RunSummary

EXIT_OK, EXIT_INTERNAL, EXIT_INPUT, EXIT_NOT_CONVERGED, EXIT_CHECK_FAILED, EXIT_INTERRUPTED = 0, 1, 2, 3, 4, 130
USER_ERRORS = (CaseError, ThroatError, LeadingEdgeError, MeshingError)
"""Exceptions that are the user's input, printed as one message (exit 2)."""


class Console:
    """Messages for the user: normal, --verbose detail, --quiet for scripts (errors always)."""

    def __init__(self, verbose: bool = False, quiet: bool = False):
        self.verbose, self.quiet = verbose, quiet

    def info(self, message: str) -> None:
        if not self.quiet:
            print(message)

    def detail(self, message: str) -> None:
        if self.verbose and not self.quiet:
            print(message)

    def warn(self, message: str) -> None:
        if not self.quiet:
            print(f"bladegen: warning: {message}", file=sys.stderr)

    def error(self, message: str) -> None:
        print(f"bladegen: error: {message}", file=sys.stderr)

    @property
    def progress(self) -> bool:
        """Progress bars only in a terminal, not in logs."""
        return not self.quiet and sys.stderr.isatty()


def load_case(case_dir: Path) -> Case:
    """The validated case (bladegen.app.case.load_case), imported when a command reads one: the
    command line itself (its help) loads no numpy, scipy, gmsh or matplotlib."""
    from .case import load_case as read_case

    return read_case(case_dir)


def output_dir(case_dir: Path, out_root: str | None) -> Path:
    """CASE_DIR/output, or OUT_ROOT/<case directory name> (see the module docstring)."""
    case_dir = Path(case_dir)
    if out_root is None:
        return case_dir / "output"
    return Path(out_root) / case_dir.resolve().name


def format_checks(report: GeometryReport) -> str:
    """The check verdicts and key numbers of a geometry report."""
    rows = [f"  {'pass' if c.passed else 'FAIL'}  {name.replace('_', ' ')}" for name, c in report.checks.items()]
    throat = report.throat
    if throat.design is not None:
        rows.append(f"  throat o = {throat.value:.6f} (input {throat.design:.6f}), perpendicularity error "
                    f"{throat.perpendicularity_error_deg:.2e} deg, node moved {throat.node_moved_by or 0.0:.4f} "
                    f"from the case's guess")
    else:
        rows.append(f"  throat o = {throat.value:.6f} (shortest distance from the neighbour's trailing edge)")
    rows.append(f"  area {report.blade_area:.5f}, max thickness {report.max_thickness.value:.4f} at "
                f"x = {report.max_thickness.at.x:.3f}, TE wedge {report.trailing_edge_wedge_deg:.2f} deg, "
                f"CL (Zweifel) {report.lift_coefficient:.3f}, turning {report.turning}")
    rows += [f"  {line}" for line in report.details.summary_lines()]
    return "\n".join(rows)


def stage_note(stage) -> str:
    """'reused', or the stage's time and why it ran (bladegen.app.run.reuse.rerun_reason), for --verbose."""
    return "reused" if stage.reused else f"{stage.seconds:.2f} s, ran because {stage.reason}"


def cmd_design(args, console: Console) -> int:
    from bladegen.analysis import analyse

    from bladegen.app.run.pipeline import design_stage

    case = load_case(args.case)
    out = output_dir(args.case, args.out)
    section, stage = design_stage(case, out, plots=chosen_plots(args, ALL_PLOTS))
    console.info(f"{case.name}: geometry {'up to date' if stage.reused else 'written'} in {out}")
    console.detail(f"  design: {stage_note(stage)}")
    console.info(format_checks(analyse(section)))
    return EXIT_OK


def cmd_check(args, console: Console) -> int:
    from bladegen.analysis import analyse
    from bladegen.section_builder import build_section

    case = load_case(args.case)
    report = analyse(build_section(case.blade, case.name, case.source))
    console.info(f"{case.name}:")
    console.info(format_checks(report))
    return EXIT_OK if report.all_checks_passed else EXIT_CHECK_FAILED


def cmd_search(args, console: Console) -> int:
    import time

    from bladegen.search import search
    from bladegen.section_builder import build_section

    from bladegen.app.run.atomic import staged_outputs
    from bladegen.app.run.writers import write_json

    case = load_case(args.case)
    if case.kind != "spline":
        raise CaseError(f"{case.source}: search varies spline parameters; this case reads its blade from "
                        f"{case.blade.coordinates.name} ([blade] coordinates), so there is nothing to search")
    if args.surface not in case.blade.search:
        raise CaseError(f"{case.source}: no [search.{args.surface}] table: add candidate ranges for the "
                        f"{args.surface} surface")
    blade = build_section(case.blade, case.name, case.source) if args.surface == "pressure" else None
    start = time.perf_counter()
    result = search(case.blade, args.surface, blade=blade, progress=console.progress)
    summary = result.summary(case.blade.search[args.surface].keep, time.perf_counter() - start)
    out = output_dir(args.case, args.out)
    with staged_outputs(out) as stage:
        write_json(summary.to_json(), stage / f"search_{args.surface}.json")
    console.info(
        f"{case.name} {args.surface} search: {summary.sets} sets, {summary.passed_all} pass every check, "
        f"{summary.wall_s:.2f} s; written to {out / f'search_{args.surface}.json'}"
    )
    for row in summary.best:
        values = ", ".join(f"{n} = {row.values[n]:.6g}" for n in result.names)
        console.info(f"  #{row.rank}: Delta-Cx = {row.objective:.5f}  ({values})")
    return EXIT_OK


def cmd_mesh(args, console: Console) -> int:
    from bladegen.app.run.pipeline import design_stage, mesh_stage, passage_spec, surface_points

    case = load_case(args.case)
    out = output_dir(args.case, args.out)
    level = args.level or case.mesh.level
    elements = args.elements or case.mesh.elements
    plots = chosen_plots(args, ALL_PLOTS)
    section, design = design_stage(case, out, plots)
    console.detail(f"  design: {stage_note(design)}")
    points = surface_points(case, section, level)
    mesh, stage = mesh_stage(case, points, passage_spec(case, section, points), design, level, elements, out, plots)
    cells = mesh.triangles.shape[0] + mesh.quads.shape[0]
    console.info(
        f"{case.name}: {level} {elements} mesh, {cells} cells, {mesh.periodic_pairs.shape[0]} periodic pairs "
        f"({'reused' if stage.reused else f'{stage.seconds:.2f} s'}); written to {out}"
    )
    console.detail(f"  mesh: {stage_note(stage)}")
    return EXIT_OK


def chosen_plots(args, default: Plots) -> Plots:
    """--no-plots, --all-plots, or the command's default choice of pictures."""
    if getattr(args, "no_plots", False):
        return NO_PLOTS
    return ALL_PLOTS if getattr(args, "all_plots", False) else default


def run_stages(case: Case, out: Path, solver: str, level: str, elements: str, console: Console,
               plots: Plots = KEY_PLOTS_ONLY):
    """Design, mesh (solvers that need one) and solve, reusing current stages; (summary, stages)."""
    from bladegen.app.run.pipeline import run_case

    summary, done = run_case(case, out, solver, level, elements, plots, console.progress,
                             announce=lambda stage: console.info(f"{case.name}: {stage} ..."))
    for stage in done:
        console.detail(f"  {stage.name}: {stage_note(stage)}")
    closure = summary.trailing_edge_closure
    if closure is not None and closure.automatic:
        from bladegen.closure import closure_note

        console.info(f"{case.name}: {closure_note(closure.kind, True)}: a wedge {closure.length_ratio:g} "
                     f"thicknesses long")
    print_warnings(case, summary, console)
    return summary, done


def print_warnings(case: Case, summary: RunSummary, console: Console) -> None:
    """The flow solution's warnings and the boundary layer's."""
    for warning in summary.warnings:
        console.warn(f"{case.name}: {warning}")


def summary_table(rows: list[tuple[str, RunSummary, list]]) -> str:
    header = f"{'case':<16}{'solver':<8}{'conv':<6}{'iter':>6}{'drop':>7}{'wall s':>8}{'cells':>8}" \
             f"{'exit deg':>10}{'exit M':>8}{'mass err':>10}{'loss':>9}  stages"
    lines = [header, "-" * len(header)]
    for name, run, done in rows:
        s = run.flow
        drop = "-" if s.residual_drop is None else f"{s.residual_drop:.1f}"
        exit_mach = "-" if s.exit_mach is None else f"{s.exit_mach:.3f}"
        reused = ",".join(f"{d.name.split('_')[0]}:{'reused' if d.reused else 'run'}" for d in done)
        note = "" if s.within_range else "  (partly outside the method's range: see warnings)"
        lines.append(
            f"{name:<16}{s.solver:<8}{'yes' if s.converged else 'NO':<6}{s.iterations:>6}{drop:>7}"
            f"{s.wall_s:>8.2f}{s.cells:>8}{s.exit_flow_angle_deg:>10.2f}{exit_mach:>8}"
            f"{s.mass_flow_error:>10.1e}{s.loss:>9.1e}  {reused}{note}"
        )
    return "\n".join(lines)


def not_converged_message(name: str, solver: str, summary: RunSummary) -> str:
    """The error line for a flagged (not converged) solution, with the summary's hint if any."""
    hint = f"; {summary.hint}" if summary.hint else ""
    return f"{name}: the {solver} solution did not converge ({summary.flow.reason}); results are flagged{hint}"


def coupling_failed(name: str, summary: RunSummary, console: Console) -> bool:
    """True (and an error line) when the coupled viscous-inviscid solution did not converge."""
    coupled = None if summary.viscous is None else summary.viscous.interaction
    if coupled is None or coupled["converged"]:
        return False
    console.error(f"{name}: the coupled viscous-inviscid solution did not converge ({coupled['message']}); its "
                  f"boundary layers and profile loss are flagged")
    return True


def cmd_solve(args, console: Console) -> int:
    case = load_case(args.case)
    return solve_cases([(args.case, case)], args, console)


def load_cases(case_dirs: list[Path], out_root: str | None) -> list[tuple[Path, Case]]:
    """Every case validated, and its blade built, before any is run; two cases may not share an
    output folder."""
    from bladegen.app.run.pipeline import case_section

    given: dict[Path, Path] = {}
    for d in map(Path, case_dirs):
        if d.resolve() in given:
            raise CaseError(f"{d}: given twice (as {given[d.resolve()]} and {d}); give each case directory once")
        given[d.resolve()] = d
    cases = [(Path(d), load_case(d)) for d in case_dirs]
    for _, case in cases:
        case_section(case)
    seen: dict[Path, Path] = {}
    for case_dir, _ in cases:
        out = output_dir(case_dir, out_root).resolve()
        if out in seen:
            raise CaseError(f"{case_dir} and {seen[out]} would both write to {out}: case directories run "
                            f"together with --out need different names")
        seen[out] = case_dir
    return cases


def solve_cases(cases: list[tuple[Path, Case]], args, console: Console) -> int:
    """Run every case with its (or the command line's) solver and level; print the table."""
    rows, outs, status = [], [], EXIT_OK
    for case_dir, case in cases:
        out = output_dir(case_dir, args.out)
        solver = args.solver or case.solver.name
        summary, done = run_stages(case, out, solver, args.level or case.mesh.level, case.mesh.elements, console,
                                   plots=chosen_plots(args, KEY_PLOTS_ONLY))
        rows.append((case.name, summary, done))
        outs.append(out)
        if not summary.flow.converged:
            console.error(not_converged_message(case.name, solver, summary))
            status = EXIT_NOT_CONVERGED
        if coupling_failed(case.name, summary, console):
            status = EXIT_NOT_CONVERGED
    console.info(summary_table(rows))
    from bladegen.app.viscous.stage import format_viscous

    for name, summary, _ in rows:
        if summary.viscous is not None:
            console.info(format_viscous(name, summary.viscous))
    if len(cases) > 1:
        from bladegen.app.review.compare import compare_cases, format_table

        target = Path(args.out) if args.out else outs[-1]
        console.info(format_table(compare_cases([c for _, c in cases], outs, target)))
        console.info(f"comparison written to {target}: compare.png, compare.csv, compare.json")
    return status


def cmd_run(args, console: Console) -> int:
    return solve_cases(load_cases(args.cases, args.out), args, console)


def cmd_bl(args, console: Console) -> int:
    from bladegen.app.run.pipeline import case_section
    from bladegen.app.viscous.stage import current_solve, format_viscous, viscous_stage

    case = load_case(args.case)
    if case.viscous is None:
        raise CaseError(f"{case.source}: no [viscous] table: add one with reynolds (on the axial chord and the "
                        f"isentropic exit state) and turbulence_intensity [%] to compute the boundary layers")
    out = output_dir(args.case, args.out)
    solve = current_solve(case, out)
    from bladegen.app.run.summary import RunSummary

    layers, stage = viscous_stage(case, case_section(case), solve, out, chosen_plots(args, ALL_PLOTS),
                                  strict=True)
    summary = RunSummary.from_json(layers)
    print_warnings(case, summary, console)
    console.info(format_viscous(case.name, summary.viscous))
    console.info(f"{case.name}: boundary layers {'up to date' if stage.reused else 'written'} in {out}")
    return EXIT_NOT_CONVERGED if coupling_failed(case.name, summary, console) else EXIT_OK


def cmd_bucket(args, console: Console) -> int:
    from bladegen.app.viscous.bucket import at_exit_mach, format_bucket, parse_incidence, run_bucket

    incidences = parse_incidence(args.incidence)
    case = at_exit_mach(load_case(args.case), args.exit_mach)
    points, root, seconds = run_bucket(case, output_dir(args.case, args.out), incidences, args.solver, args.level,
                                       plots=not args.no_plots,
                                       progress=lambda p: console.detail(f"  incidence {p.incidence:g}: {p.status}"))
    console.info(format_bucket(points))
    console.info(f"{case.name}: {len(points)} incidences in {seconds:.1f} s; written to {root}: bucket.csv, "
                 f"bucket.json{'' if args.no_plots else ', bucket.png'}")
    return EXIT_OK


def cmd_compare(args, console: Console) -> int:
    from bladegen.app.review.compare import compare_cases, format_table

    cases = load_cases(args.cases, None)
    outs = [output_dir(case_dir, None) for case_dir, _ in cases]
    target = Path(args.out) if args.out else outs[-1]
    console.info(format_table(compare_cases([c for _, c in cases], outs, target)))
    console.info(f"comparison written to {target}: compare.png, compare.csv, compare.json")
    return EXIT_OK


def cmd_report(args, console: Console) -> int:
    from bladegen.app.review.report import write_report

    case = load_case(args.case)
    out = output_dir(args.case, args.out)
    if not (out / "geometry.json").exists():
        raise CaseError(f"{out}: no outputs yet; run `bladegen run {args.case}` (or design) first")
    console.info(f"{case.name}: report written to {write_report(case, out)}")
    return EXIT_OK


def cmd_fit(args, console: Console) -> int:
    from .fitting import fit_case

    case = load_case(args.case)
    source = Path(args.case).resolve()
    out = Path(args.out) if args.out else source.parent / f"{source.name}_fitted"
    outcome = fit_case(case, out, args.tolerance, args.nodes, solve=args.solve)
    for surface in (outcome.result.suction, outcome.result.pressure):
        q = surface.quality
        console.info(f"  {surface.name}: {surface.nodes.shape[0]} nodes, max deviation {q.max_deviation:.3g} b, RMS "
                     f"{q.rms_deviation:.3g} b; tolerance {args.tolerance:g} {'met' if q.tolerance_met else 'NOT met: ' + q.reason}")
        signs = q.slope_sign_changes
        console.info(f"    slope-of-curvature sign changes after P1: points {signs['points']}, fit {signs['fit']} "
                     f"(least squares alone {signs['plain_fit']}; the paper asks at most 1)")
    if outcome.solve:
        low, high = outcome.solve.x_range
        for surface in ("suction", "pressure"):
            d = getattr(outcome.solve, surface)
            console.info(f"  Euler {surface}: |M_fitted - M_original| max {d.max_abs_mach_difference:.4f}, mean "
                         f"{d.mean_abs_mach_difference:.4f} over {low:g} < x < {high:g}")
    console.info(f"{case.name}: fitted case written to {outcome.directory} (fit/fit.json, fit/fit.png)")
    return EXIT_OK


def cmd_live(args, console: Console) -> int:
    from .live import missing_modules

    missing = missing_modules()
    if missing:
        console.error(f"`bladegen live` needs the optional extra \"live\" ({', '.join(missing)} not installed): "
                      f"pip install \"bladegen[live]\"")
        return EXIT_INPUT
    from .live.server import serve

    serve(args.case, args.host, args.port, not args.no_browser, console.info)


def cmd_optimise(args, console: Console) -> int:
    from bladegen.app.studies.executor import cluster, require_extra
    from bladegen.app.studies.optimise import run_optimise

    require_extra("optimise", "distributed")
    case = load_case(args.case)
    out = Path(args.out) if args.out else Path(args.case).resolve().parent / f"{Path(args.case).resolve().name}_optimised"
    command = " ".join(["bladegen optimise", str(args.case)] + (["--out", args.out] if args.out else []))
    with cluster(args.scheduler, args.workers) as executor:
        console.info(f"{case.name}: optimising on {executor.workers} worker(s) ({executor.address}) ...")
        result = run_optimise(case, out, executor, command, progress=console.detail)
    console.info(f"{case.name}: {result.evaluations} designs ({result.rejected} rejected) in {result.seconds:.1f} s; "
                 f"new case written to {result.directory}")
    console.info(f"  {'Euler, medium mesh':<22}{'start':>10}{'optimised':>11}")
    for key, value in result.after.items():
        cells = ["-" if v is None else f"{v:.4f}" for v in (result.before[key], value)]
        console.info(f"  {key:<22}{cells[0]:>10}{cells[1]:>11}")
    return EXIT_OK


def cmd_sweep(args, console: Console) -> int:
    from bladegen.app.studies.executor import cluster, require_extra
    from bladegen.app.studies.sweep import run_sweep, sweep_spec

    require_extra("sweep", "distributed", "pyarrow")
    case = load_case(args.case)
    spec = sweep_spec(case, args.vary or [], args.solver, args.level)
    with cluster(args.scheduler, args.workers) as executor:
        result = run_sweep(case, output_dir(args.case, args.out), spec, executor, plots=not args.no_plots,
                           progress=console.detail, say=console.info)
    console.info(f"{case.name}: {len(result.rows)} points, {result.solved} solved, {result.failed} failed, "
                 f"{result.reused} reused, {result.seconds:.1f} s ({result.designs_per_second:.2f} designs/s on "
                 f"{result.workers} worker(s)); table {result.directory / 'sweep.csv'}")
    return EXIT_OK


def cmd_stack(args, console: Console) -> int:
    from bladegen.app.stack.command import run_stack
    from bladegen.app.stack.case import load_stack

    spec = load_stack(args.case)
    out = output_dir(args.case, args.out)
    result = run_stack(spec, out, args.sections, plots=not args.no_plots, warn=lambda m: console.warn(f"{spec.name}: {m}"))
    loft = result.loft
    console.info(f"{spec.name}: {len(result.sections)} sections lofted into a closed solid, volume {loft.volume:.6g} "
                 f"{spec.unit}^3 ({loft.volume_method}), STL {loft.triangles} triangles, {result.seconds:.2f} s; "
                 f"written to {out}")
    return EXIT_OK


OUT_HELP = "output root: outputs go to OUT/<case directory name> (default CASE_DIR/output)"


def directory_argument(text: str) -> str:
    """An --out directory: not empty (an empty path wrote into the current directory)."""
    if not text.strip():
        raise argparse.ArgumentTypeError(f"{text!r}: an empty path; give a directory (\".\" for this one)")
    return text


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="bladegen", description=__doc__.splitlines()[0])
    verbosity = parser.add_mutually_exclusive_group()
    verbosity.add_argument("--verbose", action="store_true", help="print more detail")
    verbosity.add_argument("--quiet", action="store_true", help="print errors only")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    levels, solvers = tuple(LEVELS), tuple(SOLVERS.names())

    def command(name: str, handler, help_text: str, cases: str = "one", out: bool = True, plots: str = ""):
        p = sub.add_parser(name, help=help_text, description=help_text)
        if cases == "one":
            p.add_argument("case", type=Path, metavar="CASE_DIR", help="case directory holding case.toml")
        else:
            p.add_argument("cases", nargs="+", type=Path, metavar="CASE_DIR")
        if out:
            p.add_argument("--out", metavar="OUT", type=directory_argument, help=OUT_HELP)
        if plots:
            choice = p.add_mutually_exclusive_group()
            choice.add_argument("--no-plots", action="store_true", help="write tables only, no pictures (scripts, sweeps)")
            if plots == "key":
                choice.add_argument("--all-plots", action="store_true",
                                    help="also draw mesh.png and cubic_vs_quartic.png (drawn by default only by "
                                         "`bladegen mesh` and `bladegen design`)")
        p.set_defaults(handler=handler)
        return p

    command("design", cmd_design, "build the blade, write blade.csv/.dat, geometry.json and plots", plots="all")
    command("check", cmd_check, "build the blade and print the paper's geometric checks", out=False)
    p = command("search", cmd_search, "run the search routine (eq. 22) over the case's candidate grid")
    p.add_argument("--surface", choices=("suction", "pressure"), default="suction")
    p = command("mesh", cmd_mesh, "mesh the blade passage (gmsh, periodic) and write mesh files", plots="all")
    p.add_argument("--level", choices=levels, help="refinement level (default: the case's [mesh] level)")
    p.add_argument("--elements", choices=ELEMENTS, help="tri or quad (default: the case's [mesh] elements)")
    for name, handler, text in (
        ("solve", cmd_solve, "solve the cascade flow (design and mesh first when missing or out of date)"),
        ("run", cmd_run, "design, mesh, solve and post-process; with several cases, compare them"),
    ):
        p = command(name, handler, text, cases="one" if name == "solve" else "many", plots="key")
        p.add_argument("--solver", choices=solvers, help="flow solver (default: each case's [solver] name)")
        p.add_argument("--level", choices=levels, help="mesh level (default: each case's [mesh] level)")
    command("bl", cmd_bl, "march the boundary layers ([viscous]) on the case's stored flow solution", plots="all")
    p = command("bucket", cmd_bucket, "profile loss, exit angle and transition against incidence (the loss bucket), "
                "the blade kept, its boundary layers coupled ([viscous])", plots="all")
    p.add_argument("--incidence", required=True, metavar="LO:HI:N",
                   help="incidences from LO to HI [deg], N of them (--incidence=-10:10:11 for a negative LO)")
    p.add_argument("--solver", choices=solvers, help="flow solver (default: panel, the one the layers couple to)")
    p.add_argument("--level", choices=levels, help="point / mesh level (default: the case's [mesh] level)")
    p.add_argument("--exit-mach", type=float, metavar="M", help="isentropic exit Mach number (default: the case's)")
    p = command("compare", cmd_compare, "overlay surface Mach, curvature and shapes of solved cases; key figures",
                cases="many", out=False)
    p.add_argument("--out", metavar="DIR", type=directory_argument, help="directory of the comparison (default: the last case's output)")
    cluster_help = ("address of a running Dask scheduler (e.g. tcp://host:8786); default: a local cluster on this "
                    "machine's cores")
    for name, handler, text in (
        ("optimise", cmd_optimise, "optimise the blade shape over the case's [optimise] variables; write a new case"),
        ("sweep", cmd_sweep, "design, mesh and solve the case over a grid or latin hypercube of inputs ([sweep], --vary)"),
    ):
        p = command(name, handler, text, out=name == "sweep")
        p.add_argument("--scheduler", metavar="ADDRESS", help=cluster_help)
        p.add_argument("--workers", type=int, metavar="N",
                       help="workers of the local cluster (default: the machine's cores; 0: no cluster, this process)")
    p = sub.choices["optimise"]
    p.add_argument("--out", metavar="NEW_CASE_DIR", type=directory_argument,
                   help="the new case directory (default: CASE_DIR_optimised beside it)")
    p = sub.choices["sweep"]
    p.add_argument("--vary", action="append", metavar="KEY=LO:HI:N",
                   help="vary a number of the case file (repeatable; replaces [sweep.vary]): KEY=LO:HI:N for a full "
                        "factorial, KEY=LO:HI for a latin hypercube of [sweep] samples points (default 16)")
    p.add_argument("--solver", choices=solvers, help="flow solver (default: [sweep] evaluator, else the case's)")
    p.add_argument("--level", choices=levels, help="level (default: [sweep] level, else the case's [mesh] level)")
    p.add_argument("--no-plots", action="store_true", help="write the table only")
    command("report", cmd_report, "write one self-contained HTML page with every plot and table of the case")
    p = command("fit", cmd_fit, "re-express a coordinate case as a parametric quartic-spline case", out=False)
    p.add_argument("--out", metavar="NEW_CASE_DIR", type=directory_argument,
                   help="the new case directory (default CASE_DIR_fitted)")
    p.add_argument("--tolerance", type=float, default=DEFAULT_TOLERANCE, metavar="T",
                   help=f"largest normal distance of the points from the fitted surfaces [axial chords] "
                        f"(default {DEFAULT_TOLERANCE:g})")
    p.add_argument("--nodes", type=int, metavar="N", help="nodes per surface, P1 to the trailing edge (default: "
                                                          "added until the tolerance is met or stops improving)")
    p.add_argument("--solve", action="store_true", help="also compare the Euler surface Mach numbers of the "
                                                        "original and the fitted blade")
    p = command("stack", cmd_stack, "stack sections into a 3D blade (stack.toml): blade3d.step, blade3d.stl, "
                "sections.csv and pictures", plots="all")
    p.add_argument("--sections", type=int, metavar="N", help="also N sections evenly from hub to tip (default: "
                                                             "the stack file's sections only)")
    p = command("live", cmd_live, "design in the browser: every input a control, curvature, checks and surface "
                "Mach live (needs the extra bladegen[live])", out=False)
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1, this machine only)")
    p.add_argument("--port", type=int, default=5006, help="port (default 5006; 0 takes a free one)")
    p.add_argument("--no-browser", action="store_true", help="print the address without opening a browser")
    return parser


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so that staging directories are cleaned up on the way out."""


def _terminate(signum, frame):
    raise Terminated()


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    console = Console(args.verbose, args.quiet)
    previous = signal.signal(signal.SIGTERM, _terminate) if threading.current_thread() is threading.main_thread() \
        else None
    try:
        return args.handler(args, console)
    except USER_ERRORS as error:
        console.error(str(error))
        return EXIT_INPUT
    except KeyboardInterrupt:
        console.error("interrupted; earlier outputs are left as they were")
        return EXIT_INTERRUPTED
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
