"""report.html as a reader meets it: the verdict first, the pictures, labelled tables with units,
the case file last, and no Python repr anywhere (panel method, coarse, A1)."""

from __future__ import annotations

import json
from html import unescape
from html.parser import HTMLParser

import pytest
from helpers import fresh_case

from bladegen.app.case import load_case
from bladegen.app.cli import EXIT_INPUT, EXIT_OK, main
from bladegen.app.review.report import build_report
from bladegen.errors import CaseError
from solver.interface import FlowSummary


class Page(HTMLParser):
    """The page's parts in order: headings, images, tables (rows of cell texts), the <pre>, and
    the text a reader sees outside <style> and <pre>."""

    def __init__(self, page: str):
        super().__init__()
        self.order: list[tuple[str, str]] = []
        self.tables: list[list[list[str]]] = []
        self.visible: list[str] = []
        self.sections: dict[str, str] = {}
        self._open: list[str] = []
        self._cell: list[str] | None = None
        self.feed(page)

    def handle_starttag(self, tag, attrs):
        self._open.append(tag)
        attrs = dict(attrs)
        if tag == "img":
            self._open.pop()
            self.order.append(("img", attrs.get("alt", "")))
        elif tag == "table":
            self.tables.append([])
            self.order.append(("table", str(len(self.tables) - 1)))
        elif tag == "tr":
            self.tables[-1].append([])
        elif tag in ("td", "th"):
            self._cell = []
        elif tag == "pre":
            self.order.append(("pre", ""))
        elif tag == "meta":
            self._open.pop()

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self.tables[-1][-1].append("".join(self._cell).strip())
            self._cell = None
        if self._open and self._open[-1] == tag:
            self._open.pop()

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)
        if self._open and self._open[-1] in ("h1", "h2", "h3"):
            self.order.append((self._open[-1], data.strip()))
        if not {"style", "pre"} & set(self._open):
            self.visible.append(data)

    def headings(self, level: str) -> list[str]:
        return [text for tag, text in self.order if tag == level]

    def index(self, tag: str, text: str | None = None) -> int:
        return next(i for i, (t, x) in enumerate(self.order) if t == tag and (text is None or x == text))

    def rows(self) -> dict[str, list[str]]:
        """Every table row by its first cell."""
        return {row[0]: row[1:] for table in self.tables for row in table if row}


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    root = tmp_path_factory.mktemp("report")
    case = fresh_case("A1", root / "cases" / "A1")
    out = root / "out"
    assert main(["--quiet", "run", str(case), "--solver", "panel", "--level", "coarse", "--out", str(out)]) == EXIT_OK
    assert main(["--quiet", "report", str(case), "--out", str(out)]) == EXIT_OK
    page = (out / "A1" / "report.html").read_text()
    return case, out / "A1", page, Page(page)


def test_the_verdict_comes_first_then_the_pictures_the_tables_and_the_case_file(solved):
    _, _, _, page = solved
    assert page.headings("h2") == ["Verdict", "Pictures", "Geometry", "Flow solution", "Case file"]
    assert page.headings("h3") == ["Key figures", "Geometric checks"]  # inside the verdict
    first_image = page.index("img")
    assert page.index("h2", "Verdict") < page.index("h3", "Key figures") < first_image < page.index("h2", "Geometry")
    assert [alt for tag, alt in page.order if tag == "img"][:2] == ["Cascade", "Surface Mach number"]
    assert page.index("pre") > max(i for i, (tag, _) in enumerate(page.order) if tag in ("table", "img"))


def test_the_verdict_says_converged_out_of_range_and_which_checks_fail_where(solved):
    _, out, source, page = solved
    summary = json.loads((out / "summary.json").read_text())
    geometry = json.loads((out / "geometry.json").read_text())
    verdict = unescape(source[source.index("id='verdict'"):source.index("<h2>Pictures</h2>")])
    assert summary["converged"] and "Panel solution converged (coarse, 198 panels)" in verdict
    assert summary["within_range"] is False and "outside the method's range" in verdict
    assert all(w in " ".join(page.visible) for w in summary["warnings"])
    failed = [name for name, check in geometry["checks"].items() if not check["passed"]]
    assert len(failed) == 3 and f"3 of {len(geometry['checks'])} geometric checks fail" in verdict
    rows = page.rows()
    assert rows["suction convex"] == ["FAIL", "(1.000, -1.000)"]  # the largest curvature, at the trailing edge
    changes = geometry["checks"]["pressure_slope_of_curvature_at_most_one_sign_change"]["sign_changes"]
    assert rows["pressure slope of curvature at most one sign change"] == [
        "FAIL", ", ".join(f"({p['x']:.3f}, {p['y']:.3f})" for p in changes)]
    assert rows["surfaces do not cross"] == ["pass", ""]


def test_figures_are_labelled_with_units_and_sensible_digits(solved):
    _, out, _, page = solved
    summary = json.loads((out / "summary.json").read_text())
    geometry = json.loads((out / "geometry.json").read_text())
    rows = page.rows()
    assert rows["exit flow angle"] == [f"{summary['exit_flow_angle_deg']:.2f}", "deg"]
    assert rows["throat o"] == [f"{geometry['throat']['value']:.5f}", "b"]
    assert rows["pitch S"] == ["1.15470", "b"]
    assert rows["blade area"] == [f"{geometry['blade_area']:.5f}", "b²"]
    assert rows["wall-clock time of the solve"] == [f"{summary['wall_s']:.2f}", "s"]
    assert rows["residual drop"] == ["– (direct solve)", "orders"]
    assert rows["circulation Gamma / (V1 b)"] == [f"{summary['details']['circulation']:.5f}", "-"]
    assert rows["per surface"] == ["suction", "pressure", "unit"]
    assert rows["trailing-edge angle"][-1] == "deg" and rows["largest curvature C"][-1] == "1/b"
    for table in page.tables:  # every figure-value-unit table has a unit column
        if table[0] == ["figure", "value", "unit"]:
            assert all(len(row) == 3 for row in table)


def test_no_raw_keys_nor_python_reprs(solved):
    _, out, _, page = solved
    text = " ".join(page.visible)
    for mark in ("{", "}", "None", "True", "False", "':", "_deg", "wall_s"):
        assert mark not in text, mark
    labels = set(page.rows())
    for name in ("summary.json", "geometry.json"):
        keys = {key for key in json.loads((out / name).read_text()) if "_" in key}  # words are fine as labels
        assert keys and not keys & labels, keys & labels
    assert "min_cell_area" not in text and "n_nodes" not in text


def test_the_summary_comes_back_typed(solved):
    _, out, _, _ = solved
    data = json.loads((out / "summary.json").read_text())
    summary = FlowSummary.from_json(data)
    assert summary.warnings == tuple(data["warnings"]) and summary.within_range is False
    assert summary.to_json() == {key: data[key] for key in summary.to_json()}


def test_a_solution_that_did_not_converge_says_so_first(solved):
    case, out, _, _ = solved
    path = out / "summary.json"
    original = path.read_text()
    try:
        data = json.loads(original)
        data.update(converged=False, reason="max_iterations = 200 reached", iterations=200)
        path.write_text(json.dumps(data))
        page = build_report(load_case(case), out)
    finally:
        path.write_text(original)
    verdict = unescape(page[page.index("id='verdict'"):page.index("<h2>Pictures</h2>")])
    first = verdict[verdict.index("<p"):verdict.index("</p>")]
    assert first.startswith("<p class='bad'>Panel solution did NOT converge") and "after 200 iterations" in first
    assert "max_iterations = 200 reached" in first
    assert "<th>converged</th><td class='text'>no</td>" in page


def test_a_damaged_output_is_a_clean_error(solved, tmp_path, capsys):
    case, out, _, _ = solved
    path = out / "geometry.json"
    original = path.read_text()
    try:
        data = json.loads(original)
        del data["throat"]
        path.write_text(json.dumps(data))
        with pytest.raises(CaseError, match="geometry.json: damaged or incomplete.*throat"):
            build_report(load_case(case), out)
        assert main(["report", str(case), "--out", str(out.parent)]) == EXIT_INPUT
        assert "geometry.json" in capsys.readouterr().err
    finally:
        path.write_text(original)
