"""The model's constants against the SPEC text, and the SPEC tables against their formulas.

This is the one file that hard-codes nothing: every expected value is parsed
from dut/SPEC.md with a regular expression (so an edit to the SPEC is seen at
once) or recomputed from the formula the SPEC states.  It also checks that the
model test suite cites every requirement of SPEC sections 3-10 and REQ-SYS-1.
"""

from __future__ import annotations

import ast
import itertools
import math
import re
from pathlib import Path

import pytest

from siftqual.model import constants as C  # noqa: N812 (short, read everywhere)
from siftqual.model import demosaic, record
from siftqual.model.config import FEATURE_LIMIT_MAX, PipelineConfig

HERE = Path(__file__).resolve().parent
#: The files of this suite (the RX/TX tests in this folder belong to another owner).
SUITE = [
    "test_demosaic.py",
    "test_grey.py",
    "test_pyramid.py",
    "test_detect.py",
    "test_gradient.py",
    "test_descriptor.py",
    "test_record.py",
    "test_matcher.py",
    "test_pipeline.py",
    "test_match_core.py",
    "test_engine_budget.py",
    "test_spec_tables.py",
]


def _one(pattern: str, text: str, flags: int = 0) -> re.Match:
    found = list(re.finditer(pattern, text, flags))
    assert len(found) == 1, f"SPEC pattern {pattern!r} found {len(found)} times"
    return found[0]


def _section(text: str, first: int, last: int) -> str:
    """The SPEC text from heading '## first.' up to heading '## last+1.'."""
    start = _one(rf"^## {first}\. ", text, re.MULTILINE).start()
    end = _one(rf"^## {last + 1}\. ", text, re.MULTILINE).start()
    return text[start:end]


# ---------------------------------------------------------------------------
# REQ-DOG kernels
# ---------------------------------------------------------------------------


def _kernel_rows(text: str) -> dict[str, tuple[float, int, tuple[int, ...]]]:
    rows = re.findall(
        r"^\|\s*`(K_\w+)`\s*\|\s*([\d.]+)\s*\|\s*(\d+)\s*\|\s*([\d ]+?)\s*\|\s*$",
        text,
        flags=re.MULTILINE,
    )
    return {n: (float(s), int(r), tuple(int(t) for t in taps.split())) for n, s, r, taps in rows}


def _model_kernels() -> dict[str, tuple[int, ...]]:
    return {"K_init": C.K_INIT, **{f"K_{i}": C.K_LAYER[i] for i in range(1, 6)}}


def _sigmas() -> dict[str, float]:
    """sigma of each kernel from REQ-DOG-1/3: camera blur 0.5 to 1.0, then layer to layer."""
    s = {"K_init": math.sqrt(1.0**2 - 0.5**2)}
    for i in range(1, 6):
        s[f"K_{i}"] = math.sqrt((1.0 * 2 ** (i / 3)) ** 2 - (1.0 * 2 ** ((i - 1) / 3)) ** 2)
    return s


def _taps_from_formula(sigma: float) -> tuple[int, ...]:
    """round(1024 g / sum g) over [-ceil(3 sigma), ceil(3 sigma)], centre absorbs the rest."""
    r = math.ceil(3 * sigma)
    g = [math.exp(-u * u / (2 * sigma * sigma)) for u in range(-r, r + 1)]
    tot = sum(g)
    t = [round(1024 * v / tot) for v in g]
    t[r] = 0
    t[r] = 1024 - sum(t)
    while t and t[0] == 0 and t[-1] == 0:
        t = t[1:-1]
    return tuple(t)


def test_kernel_table_equals_constants(spec):
    """REQ-DOG-3: the six kernels in constants.py are the SPEC table's, radius column included."""
    rows = _kernel_rows(spec.text())
    assert set(rows) == {"K_init", "K_1", "K_2", "K_3", "K_4", "K_5"}
    for name, taps in _model_kernels().items():
        _sigma, radius, spec_taps = rows[name]
        assert taps == spec_taps, name
        assert len(taps) == 2 * radius + 1, name
        assert sum(taps) == 1 << C.KERNEL_SUM_BITS == 1024
        assert taps == taps[::-1]


def test_kernel_taps_from_the_stated_formula(spec):
    """REQ-DOG-1, REQ-DOG-3: sigma column = sqrt(sigma_i^2 - sigma_{i-1}^2); taps from g."""
    rows = _kernel_rows(spec.text())
    for name, sigma in _sigmas().items():
        table_sigma, _radius, taps = rows[name]
        assert abs(table_sigma - sigma) < 5e-5, (name, sigma)
        assert _taps_from_formula(sigma) == taps, name
        assert _taps_from_formula(table_sigma) == taps, name


def test_octave_layer_counts_and_scale(spec):
    """REQ-DOG-1, REQ-DOG-2, REQ-DOG-4: four octaves, six G layers, sigma_0 = 1.0, U8.4."""
    text = spec.text()
    assert _one(r"\*\*REQ-DOG-1\*\* Four octaves `k = 0\.\.3`", text)
    assert _one(r"six Gaussian layers\s+`G\[k\]\[0\.\.5\]` and five DoG layers", text)
    assert _one(r"`sigma_i = 1\.0 \* 2\^\(i/3\)`", text)
    assert _one(r"camera blur of 0\.5\) to\s+`sigma_0 = 1\.0`", text)
    assert (C.N_OCTAVES, C.N_GAUSS, C.N_DOG, C.SIGMA0, C.CAMERA_SIGMA) == (4, 6, 5, 1.0, 0.5)
    assert [C.layer_sigma(i) for i in range(6)] == [1.0 * 2 ** (i / 3) for i in range(6)]
    assert C.DETECT_LAYERS == (1, 2, 3)
    assert _one(r"unsigned U8\.(\d+) fixed point", text).group(1) == str(C.FRAC_BITS)
    shift = int(_one(r"`G\[0\]\[0\] = \(S_init\(grey\) \+ 2\^15\) >> (\d+)`", text).group(1))
    assert shift == 2 * C.KERNEL_SUM_BITS - C.FRAC_BITS
    shift = int(_one(r"`G\[k\]\[i\] = \(S_i\(G\[k\]\[i-1\]\) \+ 2\^19\) >> (\d+)`", text).group(1))
    assert shift == 2 * C.KERNEL_SUM_BITS


def test_grey_coefficients(spec):
    """REQ-GREY-1: the Q15 coefficients and shift in demosaic.py are the SPEC's."""
    m = _one(r"`Y = \((\d+)\*R \+ (\d+)\*G \+ (\d+)\*B \+ (\d+)\) >> (\d+)`", spec.text())
    r, g, b, half, shift = (int(v) for v in m.groups())
    assert (
        r,
        g,
        b,
        shift,
    ) == (demosaic.GREY_R, demosaic.GREY_G, demosaic.GREY_B, demosaic.GREY_SHIFT)
    assert half == 1 << (shift - 1)


# ---------------------------------------------------------------------------
# REQ-KP constants
# ---------------------------------------------------------------------------


def test_detector_constants(spec):
    """REQ-KP-1, REQ-KP-4, REQ-KP-5, REQ-KP-6: M_i 12, 15, 18; edge r = 10 (160 / 121);
    the scale step in thirds of a layer; E = (r + 80) << k."""
    text = spec.text()
    got = _one(r"`M_i = R_\{i,\+1\} \+ 1`: (\d+), (\d+), (\d+) for layers 1, 2, 3", text).groups()
    assert dict(zip((1, 2, 3), map(int, got), strict=True)) == C.MARGIN
    r = int(_one(r"with `r = (\d+)`, both sides times 16", text).group(1))
    assert r == C.EDGE_R
    lhs, rhs = (int(v) for v in _one(r"`(\d+) \* tr\^2 >= (\d+) \* det16`", text).groups())
    assert (lhs, rhs) == (16 * r, (r + 1) ** 2)
    assert int(_one(r"`E = \(r \+ (\d+)\) << k`", text).group(1)) == C.EMIT_LAG
    assert _one(r"`t = div_round\(3\*\(a - b\), 2\*\(a \+ b\)\)`", text)
    assert C.SCALE_STEPS == (-1, 0, 1)


# ---------------------------------------------------------------------------
# REQ-ORI / REQ-DESC tables
# ---------------------------------------------------------------------------


def test_atan_table_from_formula(spec):
    """REQ-ORI-2: ATAN_T[n-1] = round(65536 tan((n - 0.5) pi / 128)), n = 1..32, increasing."""
    assert _one(r"`T\[n\] = round\(65536 \* tan\(\(n - 0\.5\) \* pi / 128\)\)`", spec.text())
    want = [round(65536 * math.tan((n - 0.5) * math.pi / 128)) for n in range(1, 33)]
    assert C.ATAN_T.tolist() == want
    assert all(a < b for a, b in itertools.pairwise(want))
    assert want[0] > 0 and want[-1] < 65536
    # no entry is within 1e-6 of a .5: Python's and numpy's rounding cannot disagree
    assert all(
        abs((65536 * math.tan((n - 0.5) * math.pi / 128)) % 1 - 0.5) > 1e-6 for n in range(1, 33)
    )


def test_orientation_radii(spec):
    """REQ-ORI-3: Ro from the REQ-DESC-1 table; 32 bins of 8 units; wo sigma = 1.5 s_i."""
    text = spec.text()
    assert _one(r"the radius `Ro` of the REQ-DESC-1 table", text)
    assert _one(r"(\d+) bins of (\d+) units", text).groups() == (str(C.ORI_BINS), "8")
    assert _one(r"`wo\[rho2\] = round\(255 \* exp\(-rho2 / \(2 \* \(1\.5 s_i\)\^2\)\)\)`", text)


def test_descriptor_geometry_table(spec):
    """REQ-DESC-1: the (R, r0, r1, Ro) table per layer and scale step, and its s_i column
    = 1.6 * 2^((3i + t)/9); the radii follow the stated rule."""
    rows = re.findall(
        r"^\|\s*([123])\s*\|\s*([-+]?[01])\s*\|\s*([\d.]+)\s*"
        r"\|\s*(\d+)\s*\|\s*(\d+)\s*\|\s*(\d+)\s*\|\s*(\d+)\s*\|\s*$",
        spec.text(),
        flags=re.MULTILINE,
    )
    assert len(rows) == 9
    got = {(int(i), int(t)): tuple(int(v) for v in radii) for i, t, _s, *radii in rows}
    assert got == C.WINDOW_GEOMETRY
    assert _one(r"window\s+scale `s_i = 1\.6 \* 2\^\(\(3i \+ t\)/9\)`", spec.text())
    assert _one(
        r"`round\(n \* 2\^\(\(3i \+ t - 3\)/9\)\)` with `n` = 10 for `R`, "
        r"4 for `r0`, 7 for\s+`r1` and 9",
        spec.text(),
    )
    for i, t, scale, *_ in rows:
        want = 1.6 * 2 ** ((3 * int(i) + int(t)) / 9)
        assert abs(float(scale) - want) < 5e-4
        assert C.window_scale(int(i), int(t)) == want
        assert got[(int(i), int(t))] == spec.window_geometry(int(i), int(t))
    # the widest window of a layer plus the gradient pixel is the detector margin (REQ-KP-1)
    assert {i: got[(i, 1)][0] + 1 for i in (1, 2, 3)} == C.MARGIN


def test_descriptor_layout_and_quantisation(spec):
    """REQ-DESC-2, REQ-DESC-3, REQ-DESC-4: 17 x 8 = 136 bins, clip S >> n, q << 16, 13 bits."""
    text = spec.text()
    assert _one(r"two rings of\s+8 sectors, 17 bins", text)
    assert _one(r"136 bins, value\s+`8\*sb \+ o`", text)
    assert (C.N_SPATIAL, C.N_ORIENT, C.DESC_LEN) == (17, 8, 136)
    clip = int(_one(r"`h'_j = min\(h_j, S >> (\d+)\)`", text).group(1))
    assert clip == C.CLIP_SHIFT
    m = _one(r"`q_j = min\((\d+), \(h'_j << (\d+)\) // S'\)`", text)
    assert (int(m.group(1)), int(m.group(2))) == (C.DESC_MAX, C.QUANT_SHIFT)
    assert C.DESC_MAX == (1 << C.DESC_BITS) - 1
    assert _one(r"`wd\[rho2\] = round\(255 \* exp\(-rho2 / \(2 \* \(R/2\)\^2\)\)\)`", text)


# ---------------------------------------------------------------------------
# REQ-REC, REQ-MATCH, REQ-SYS
# ---------------------------------------------------------------------------


def test_record_field_table(spec):
    """REQ-REC-1: the record's field table (msb : lsb) equals record.py's field positions."""
    sec = _section(spec.text(), 8, 8)
    rows = dict(
        (name, (int(msb), int(lsb)))
        for msb, lsb, name in re.findall(r"^\| (\d+) : (\d+) \| `?(\w+)`?", sec, re.MULTILINE)
    )
    # names in the SPEC table: X, Y, octave, orientation
    spec_fields = {
        "x": rows["X"],
        "y": rows["Y"],
        "octave": rows["octave"],
        "orient": rows["orientation"],
    }
    single = dict(
        (name, int(bit)) for bit, name in re.findall(r"^\| (\d+) \| (\w+)", sec, re.MULTILINE)
    )
    spec_fields["polarity"] = (single["polarity"], single["polarity"])
    spec_fields["flagged"] = (single["frame"], single["frame"])
    spec_fields["second"] = (single["second"], single["second"])
    for name, (msb, lsb) in spec_fields.items():
        pos, width = record._FIELDS[name]
        assert (pos, pos + width - 1) == (lsb, msb), name
    assert _one(r"`13j\+12 : 13j`, `j = 0\.\.135`", sec)
    assert _one(r"an (\d+)-bit record", sec).group(1) == str(record.RECORD_BITS)
    assert _one(r"the record is (\d+) bytes", sec).group(1) == str(record.RECORD_BYTES)


def test_matcher_constants(spec):
    """REQ-MATCH-1, REQ-MATCH-2: feature_limit_max = 4096 and SUPP_DEPTH = 16."""
    text = spec.text()
    assert int(_one(r"`feature_limit_max = (\d+)`", text).group(1)) == FEATURE_LIMIT_MAX
    assert int(_one(r"`SUPP_DEPTH = (\d+)`", text).group(1)) == C.SUPP_DEPTH


@pytest.mark.parametrize(
    "register",
    [
        "contrast_threshold",
        "feature_limit",
        "suppress_radius",
        "match_threshold",
        "ratio_q8",
        "ratio_enable",
    ],
)
def test_register_reset_values(spec, register):
    """REQ-SYS-3, REQ-KP-2, REQ-MATCH-2, REQ-MATCH-3, REQ-MATCH-6, REQ-MATCH-7: reset values."""
    m = _one(rf"^\| `{register}` \| (\d+) \| (\d+) \|", spec.text(), re.MULTILINE)
    width, reset = int(m.group(1)), int(m.group(2))
    value = int(getattr(PipelineConfig(), register))
    assert value == reset
    assert value < 1 << width


def test_sensor_size_rule(spec):
    """REQ-SYS-1: the SPEC's size rule, restated from its text, is the one the config enforces."""
    m = _one(r"`(\d+) <= W <= (\d+)` and `(\d+) <= H <= (\d+)`", spec.text())
    wlo, whi, hlo, hhi = (int(v) for v in m.groups())
    assert _one(r"each a multiple of (\d+)", spec.text()).group(1) == "16"
    d = _one(r"(\d+) x (\d+) by default", spec.text())
    assert (PipelineConfig().width, PipelineConfig().height) == (int(d.group(1)), int(d.group(2)))
    from siftqual.ground.errors import SiftqualError

    for w in range(wlo - 32, whi + 33, 8):
        ok = w % 16 == 0 and wlo <= w <= whi
        try:
            PipelineConfig(width=w, height=hlo)
            accepted = True
        except SiftqualError:
            accepted = False
        assert accepted == ok, w
    for h in range(hlo - 32, hhi + 33, 8):
        ok = h % 16 == 0 and hlo <= h <= hhi
        try:
            PipelineConfig(width=wlo, height=h)
            accepted = True
        except SiftqualError:
            accepted = False
        assert accepted == ok, h
    # 2048 is the largest value an 11-bit coordinate holds... as a count: 0..2047
    assert whi - 1 < 1 << 11 and hhi - 1 < 1 << 11


# ---------------------------------------------------------------------------
# Traceability of this suite
# ---------------------------------------------------------------------------

_REQ = re.compile(r"REQ-([A-Z]+)-(\d+)(?:\.\.(\d+))?")


def _cited(doc: str) -> set[str]:
    out = set()
    for stage, lo, hi in _REQ.findall(doc):
        for n in range(int(lo), int(hi or lo) + 1):
            out.add(f"REQ-{stage}-{n}")
    return out


#: The two checks below verify this suite, not the model: they cite no requirement.
META = {"test_every_test_cites_a_requirement", "test_sections_3_to_10_are_covered"}


def _test_docstrings() -> dict[str, str]:
    docs = {}
    for name in SUITE:
        tree = ast.parse((HERE / name).read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.FunctionDef)
                and node.name.startswith("test_")
                and node.name not in META
            ):
                docs[f"{name}::{node.name}"] = ast.get_docstring(node) or ""
    return docs


def test_every_test_cites_a_requirement(spec):
    """Suite check: every other test of this suite cites SPEC IDs, and only IDs that exist."""
    defined = set(re.findall(r"\*\*(REQ-[A-Z]+-\d+)\*\*", spec.text()))
    docs = _test_docstrings()
    assert len(docs) > 100
    for where, doc in docs.items():
        ids = _cited(doc)
        assert ids, f"{where} cites no requirement"
        assert ids <= defined, f"{where} cites unknown {sorted(ids - defined)}"


def test_sections_3_to_10_are_covered(spec):
    """Suite check: every requirement of SPEC sections 3-10, and REQ-SYS-1, has a test."""
    sec = _section(spec.text(), 3, 10)
    wanted = set(re.findall(r"\*\*(REQ-[A-Z]+-\d+)\*\*", sec)) | {"REQ-SYS-1"}
    assert len(wanted) > 35
    cited = set().union(*(_cited(d) for d in _test_docstrings().values()))
    assert not sorted(wanted - cited), f"not cited by any test: {sorted(wanted - cited)}"
