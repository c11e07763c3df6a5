"""fuzzyface.fll.Engine on pyfuzzylite's own example suite, as the Rust
suite (crates/fuzzy/tests/engine/suite.rs) runs it: every example with
reference data, row by row in order, to 1e-6 of its .fld file, or of
pyfuzzylite's live outputs where pyfuzzylite 8.0.6 itself does not
reproduce the file."""

import math
import pathlib

import fuzzylite as fl
import numpy as np
import pytest

from fuzzyface import fll, FuzzyfaceError

TOLERANCE = 1e-6
# As in the Rust suite: its .fld was written by an older fuzzylite.
REFERENCE_FROM_PYFUZZYLITE = {"terms/discrete.fll"}
EXAMPLES = pathlib.Path(fl.__file__).parent / "examples"


def read_fld(path):
    lines = [line for line in path.read_text().splitlines() if line.strip() and not line.startswith("#")]
    return lines[0].split(), np.array([[float(w) for w in line.split()] for line in lines[1:]])


def pyfuzzylite_outputs(path, inputs):
    e = fl.FllImporter().from_string(path.read_text())
    out = []
    for row in inputs:
        for v, x in zip(e.input_variables, row):
            v.value = float(x)
        e.process()
        out.append([float(np.atleast_1d(v.value)[0]) for v in e.output_variables])
    return np.array(out)


def difference(a, b):
    if a == b or (math.isnan(a) and math.isnan(b)):
        return 0.0
    d = abs(a - b)
    return math.inf if math.isnan(d) else d


def test_the_example_suite():
    assert fl.__version__ == "8.0.6"
    files = sorted(EXAMPLES.rglob("*.fll"))
    assert len(files) >= 60, f"expected about 61 examples in {EXAMPLES}, found {len(files)}"
    failures, rows_checked = [], 0
    for path in files:
        name = path.relative_to(EXAMPLES).as_posix()
        engine = fll.Engine.from_file(path)
        header, rows = read_fld(path.with_suffix(".fld"))
        ni = len(engine.input_names)
        assert header == engine.input_names + engine.output_names, name
        want = pyfuzzylite_outputs(path, rows[:, :ni]) if name in REFERENCE_FROM_PYFUZZYLITE else rows[:, ni:]
        got = engine.evaluate(rows[:, :ni])
        assert got.shape == want.shape, name
        worst = max((difference(a, b) for a, b in zip(got.ravel(), want.ravel())), default=0.0)
        rows_checked += len(rows)
        if worst > TOLERANCE:
            failures.append(f"{name}: max error {worst}")
    assert not failures, failures
    assert rows_checked > 50_000


def test_from_string_options_and_errors(tmp_path):
    path = EXAMPLES / "mamdani" / "simple_dimmer.fll"
    text = path.read_text()
    a = fll.Engine.from_file(path)
    b = fll.Engine.from_string(text)
    assert a.name == "SimpleDimmer" and a.input_names == ["Ambient"] and a.output_names == ["Power"]
    x = np.linspace(0, 1, 11).reshape(-1, 1)
    assert np.array_equal(a.evaluate(x), b.evaluate(x), equal_nan=True)
    assert a.evaluate([0.5]).shape == (1, 1)
    # The defuzzifier option is fuzzylite's: Centroid 1000 is pyfuzzylite's own default here.
    c = fll.Engine.from_string(text, defuzzifier="Centroid 1000")
    assert np.allclose(c.evaluate(x), pyfuzzylite_outputs(path, x), atol=1e-9, equal_nan=True)
    bad = text.replace("term: DARK Triangle 0.000 0.250 0.500", "term: DARK Triangle 0.000 zero 0.500")
    with pytest.raises(FuzzyfaceError, match=r"<string>:\d+:\d+: "):
        fll.Engine.from_string(bad)
    broken = tmp_path / "broken.fll"
    broken.write_text(bad)
    with pytest.raises(FuzzyfaceError, match=r"broken\.fll:\d+:\d+: "):
        fll.Engine.from_file(broken)
    with pytest.raises(FuzzyfaceError, match="cannot read"):
        fll.Engine.from_file(tmp_path / "missing.fll")
    with pytest.raises(FuzzyfaceError, match=r"inputs: expected an array of shape \(N, 1\), columns Ambient"):
        a.evaluate(np.zeros((2, 3)))
    with pytest.raises(FuzzyfaceError, match=r"inputs\[1\]: .*Ambient"):
        a.evaluate(np.array([[0.5], [np.nan]]))
    with pytest.raises(FuzzyfaceError, match="tolerance"):
        fll.Engine.from_string(text, tolerance=2.0)
    with pytest.raises(FuzzyfaceError, match="defuzzifier"):
        fll.Engine.from_string(text, defuzzifier="Median")


def test_rows_split_across_threads_equal_rows_one_at_a_time():
    # These engines have no lock-previous output and no Function term
    # reading an output, so evaluate() splits their rows across threads: the values
    # must be those of one row at a time, and a bad row is named by its
    # place in the whole array, the first one in row order.
    rng = np.random.default_rng(7)
    for name in ["mamdani/simple_dimmer.fll", "mamdani/obstacle_avoidance.fll"]:
        e = fll.Engine.from_file(EXAMPLES / name)
        x = rng.uniform(0, 1, (3000, len(e.input_names)))
        whole = e.evaluate(x)
        one = np.vstack([e.evaluate(x[i:i + 1]) for i in range(len(x))])
        assert np.array_equal(whole, one, equal_nan=True), name
        bad = x.copy()
        bad[2345, 0] = np.nan
        bad[2900, 0] = np.nan
        with pytest.raises(FuzzyfaceError, match=r"inputs\[2345\]: "):
            e.evaluate(bad)


def test_rows_that_depend_on_the_row_before_run_in_order():
    # approximation.fll's outputs are lock-previous: a row where no rule
    # fires keeps the row before's value, as pyfuzzylite keeps it. Such
    # rows sit where parts of 512 rows would start, so rows split across
    # threads (each part from a fresh scratch) would give NaN there.
    path = EXAMPLES / "takagi_sugeno" / "approximation.fll"
    e = fll.Engine.from_file(path)
    x = np.linspace(0.5, 9.5, 2000).reshape(-1, 1)
    starts = [512, 1024, 1536]
    x[starts] = 11.0
    got = e.evaluate(x)
    want = pyfuzzylite_outputs(path, x)
    assert np.isnan(e.evaluate(x[starts[:1]])).any(), "alone, an out-of-range row gives NaN"
    assert not np.isnan(want[starts]).any(), "in order, it keeps the row before's value"
    worst = max(difference(a, b) for a, b in zip(got.ravel(), want.ravel()))
    assert worst <= TOLERANCE
