"""The [optimise] and [sweep] tables and --vary: typed specs, and one message per mistake."""

from __future__ import annotations

import copy

import pytest
from helpers import CASES

from bladegen.app.case import parse_case, read_case_file
from bladegen.app.studies.spec import SweepRange
from bladegen.app.studies.sweep import parse_vary
from bladegen.errors import CaseError

OPTIMISE = {"variables": {"suction.start_angle": [2.0, 8.0]}, "objective": {"suction_bump": 1.0}}


@pytest.fixture(scope="module")
def a1_data():
    return read_case_file(CASES / "A1" / "case.toml")


def with_tables(data, **tables):
    data = copy.deepcopy(data)
    data.update(tables)
    return data


def parse(data):
    return parse_case(data, "A1/case.toml", CASES / "A1")


def test_case_without_tables_has_none(a1_data):
    case = parse(with_tables({k: v for k, v in a1_data.items() if k not in ("optimise", "sweep")}))
    assert case.optimise is None and case.sweep is None


def test_optimise_defaults(a1_data):
    spec = parse(with_tables(a1_data, optimise=OPTIMISE)).optimise
    assert spec.variables == {"suction.start_angle": (2.0, 8.0)}
    assert spec.objective == {"suction_bump": 1.0}
    assert (spec.evaluator, spec.level, spec.quantity, spec.optimiser) == ("panel", "coarse", "v_over_v2",
                                                                          "differential_evolution")


@pytest.mark.parametrize("change, message", [
    ({"evaluater": "panel"}, r'\[optimise\] evaluater = "panel": unknown key; did you mean "evaluator"'),
    ({"objective": {"suction_bumps": 1.0}}, r'did you mean "suction_bump"'),
    ({"objective": {"peak_mach": -1.0}}, r"peak_mach = -1.0: out of range; expected a number > 0"),
    ({"objective": {}}, r"\[optimise.objective\]: name at least one term"),
    ({"variables": {}}, r"\[optimise.variables\]: name at least one design variable"),
    ({"variables": {"suction.start_angle": [8.0, 2.0]}}, r"expected \[lo, hi\]"),
    ({"evaluator": "euler", "quantity": "v_over_v2"}, r'quantity = "v_over_v2": expected one of "mach_is"'),
    ({"objective": {"target": 1.0}}, r"\[optimise\] target is missing"),
    ({"optimiser": "simplex"}, r'optimiser = "simplex": expected one of "differential_evolution"'),
    ({"population": 3}, r"population = 3: out of range; expected an integer >= 5"),
    ({"relax": "suction_convex"}, r"expected a list of names"),
])
def test_optimise_mistakes(a1_data, change, message):
    with pytest.raises(CaseError, match=message):
        parse(with_tables(a1_data, optimise={**OPTIMISE, **change}))


def test_sweep_table(a1_data):
    spec = parse(with_tables(a1_data, sweep={"vary": {"flow.exit_mach": [0.6, 0.8, 3]}})).sweep
    assert spec.vary == {"flow.exit_mach": SweepRange(0.6, 0.8, 3)} and spec.sampling == "factorial"
    spec = parse(with_tables(a1_data, sweep={"sampling": "latin_hypercube", "samples": 7,
                                             "vary": {"flow.exit_mach": [0.6, 0.8]}})).sweep
    assert spec.vary == {"flow.exit_mach": SweepRange(0.6, 0.8, None)} and spec.samples == 7


@pytest.mark.parametrize("table, message", [
    ({"vary": {"flow.exit_mach": [0.6, 0.8]}}, r'expected \[lo, hi, n\].* for sampling = "factorial"'),
    ({"sampling": "latin_hypercube", "vary": {"flow.exit_mach": [0.6, 0.8, 3]}}, r"expected \[lo, hi\]"),
    ({"vary": {"flow.exit_mach": [0.6, 0.8, 0]}}, r"out of range; expected an integer >= 1"),
    ({"sampling": "sobol"}, r'sampling = "sobol": expected one of "factorial", "latin_hypercube"'),
    ({"level": "fin"}, r'did you mean "fine"'),
    ({"samples": 10, "seeds": 1}, r'unknown key; did you mean "seed"'),
])
def test_sweep_mistakes(a1_data, table, message):
    with pytest.raises(CaseError, match=message):
        parse(with_tables(a1_data, sweep=table))


def test_vary_option():
    assert parse_vary("flow.exit_mach=0.6:0.8:5") == ("flow.exit_mach", SweepRange(0.6, 0.8, 5))
    assert parse_vary("suction.nodes[0][1]=0.06:0.08") == ("suction.nodes[0][1]", SweepRange(0.06, 0.08, None))
    for bad in ("flow.exit_mach", "flow.exit_mach=0.8:0.6:3", "flow.exit_mach=a:b:3", "x=0.6:0.8:0", "x=1:1"):
        with pytest.raises(CaseError, match="--vary"):
            parse_vary(bad)
