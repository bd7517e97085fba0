"""Fault models and fault lists (REQ-FI-2)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from siftqual.fault_injection.faults import generate, read_csv, write_csv
from siftqual.fault_injection.sites import Site
from siftqual.ground.errors import SiftqualError

SITES = [
    Site("g_way[0].u_ram.mem", "match_bank_ram", "mem", 100, 64, "memory", "ring_buffer"),
    Site("u_filter.u_state_reg.g_plain.q_q", "prim_tmr_reg", "ff", 3, 1, "control", "kp_filter"),
    Site("u_regs.u_cfg_reg.g_plain.q_q", "prim_tmr_reg", "ff", 247, 1, "configuration", "cfg"),
]
BY_PATH = {s.path: s for s in SITES}


def test_same_seed_same_list() -> None:
    """A seed fixes the fault list; another seed gives another (REQ-FI-2)."""
    a = generate(SITES, 500, 10_000, seed=4)
    assert a == generate(SITES, 500, 10_000, seed=4)
    assert a != generate(SITES, 500, 10_000, seed=5)
    assert [f.fault_id for f in a] == list(range(500))


def test_uniform_over_bits_and_cycles() -> None:
    """Each site is hit in proportion to its bits; cycles cover the window (REQ-FI-2)."""
    n = 20_000
    faults = generate(SITES, n, 1_000, seed=1)
    bits = np.array([s.bits for s in SITES], float)
    want = bits / bits.sum()
    got = np.array([sum(f.site == s.path for f in faults) for s in SITES]) / n
    assert np.allclose(got, want, atol=4 * np.sqrt(want * (1 - want) / n))
    cycles = np.array([f.cycle for f in faults])
    assert cycles.min() >= 0 and cycles.max() < 1_000
    assert abs(cycles.mean() - 499.5) < 10
    for f in faults:
        site = BY_PATH[f.site]
        assert 0 <= f.word < site.depth and all(0 <= b < site.width for b in f.bits)


def test_multi_bit_upsets_are_adjacent_in_one_word() -> None:
    """An MBU is w adjacent bits of one word, never past its end (REQ-FI-2)."""
    faults = generate(SITES, 2_000, 100, seed=2, model="mbu", mbu_width=4)
    assert {f.site for f in faults} == {
        SITES[0].path,
        SITES[2].path,
    }  # the 3-bit site is too narrow
    for f in faults:
        assert f.bits == tuple(range(f.bits[0], f.bits[0] + 4))
        assert f.bits[-1] < BY_PATH[f.site].width


def test_csv_round_trip(tmp_path: Path) -> None:
    """A written fault list reads back as the same faults (REQ-FI-2)."""
    faults = generate(SITES, 50, 777, seed=3, model="mbu")
    p = tmp_path / "faults.csv"
    write_csv(p, faults, {s.path: s.depth for s in SITES})
    back = read_csv(p, BY_PATH)
    assert [(f.site, f.word, f.bits, f.cycle) for f in back] == [
        (f.site, f.word, f.bits, f.cycle) for f in faults
    ]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("site,bits\nx,1\n", "columns site, bits, cycle"),
        ("site,bits,cycle\nu_nope,1,5\n", "no such fault site"),
        ("site,bits,cycle\ng_way[0].u_ram.mem,1,5\n", "name one as"),
        ("site,bits,cycle\ng_way[0].u_ram.mem[64],1,5\n", "outside"),
        ("site,bits,cycle\nu_filter.u_state_reg.g_plain.q_q,3,5\n", "bits must be in 0..2"),
        ("site,bits,cycle\nu_filter.u_state_reg.g_plain.q_q,1;1,5\n", "named twice"),
        ("site,bits,cycle\nu_filter.u_state_reg.g_plain.q_q,a,5\n", "integers"),
        ("site,bits,cycle\n", "empty"),
    ],
)
def test_bad_fault_lists(tmp_path: Path, text: str, message: str) -> None:
    """A bad fault list is a one-line error naming the problem (REQ-FI-2)."""
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(SiftqualError, match=message):
        read_csv(p, BY_PATH)
