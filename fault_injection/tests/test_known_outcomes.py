"""Every outcome class from a fault whose outcome is known in advance (REQ-FI-4).

Each fault is chosen by what the design does, not by trying: the comments
say why it must end as asserted.  The RAM faults take their cycles from the
golden run's access trace (REQ-FI-5).
"""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest

from siftqual.fault_injection.blocks.match import classify
from siftqual.fault_injection.simulator import FaultLine
from siftqual.ground.outcomes import Outcome

from .conftest import LIMIT_MAX, MATCH, Built

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim


def _ram(b: Built) -> int:
    return next(
        i for i, s in enumerate(b.table.sites) if s.structure == "ring_buffer" and s.kind == "mem"
    )


def _first_write(b: Built, site: int, word: int) -> int:
    a = b.golden.accesses
    keys = a[(a["site"] == site) & (a["word"] == word)]["key"]
    writes = keys[(keys & 1) == 1]
    assert len(writes), "the workload writes the word"
    return int(writes[0] >> 1)


def _write_before_read(b: Built, site: int, word: int) -> int:
    """The first cycle that writes ``word`` and is followed by a read of it, not a write.

    With the feature budget a stored record may be replaced before anything reads
    it; the record written here is the one the next read (the search's read-back or
    match_tx's KP packet) takes.
    """
    a = b.golden.accesses
    keys = sorted(int(k) for k in a[(a["site"] == site) & (a["word"] == word)]["key"])
    for k, nxt in itertools.pairwise(keys):
        if k & 1 and not nxt & 1:
            return k >> 1
    raise AssertionError("the workload writes the word and then reads it")


def _outcomes(
    b: Built, faults: list[tuple[str | int, int, tuple[int, ...], int]], tmp: Path
) -> list[Outcome]:
    lines = [
        FaultLine(i, s if isinstance(s, int) else b.index(s), w, bits, c)
        for i, (s, w, bits, c) in enumerate(faults)
    ]
    res = b.run(lines, tmp)
    return [classify(res[i], b.golden.registers) for i in range(len(lines))]


def test_base_variant_classes(base: Built, tmp_path: Path) -> None:
    """masked, latent, sdc, hang and crash on the base variant (REQ-FI-4, REQ-FI-5, REQ-FI-2)."""
    ram = _ram(base)
    w5 = _write_before_read(base, ram, 5)
    got = _outcomes(
        base,
        [
            # Word 0 of bank 0 is written by the first stored keypoint before
            # anything reads it: the upset is overwritten.
            (ram, 0, (0,), 0),
            # The last word of bank 1 is never used (at most 60 of 64 slots).
            (ram, 2 * LIMIT_MAX - 1, (5,), 100),
            # A descriptor bit of a stored record, just after it is written:
            # match_tx sends the record in the frame's KP packets.
            (ram, 5, (3,), w5),
            # The register read port's bit 31 is reloaded every cycle and the
            # bench polls STATUS bits 0 and 2 only.
            (base.site("u_regs.u_rdata_reg.g_plain.q_q"), 0, (31,), 1000),
            # match_top's TxIdle (0) -> TxBusy (2), a legal encoding (the state
            # is bits 1:0 of the top's control register): at the first EOF the
            # filter waits for a done of a transmission that never started.
            ("u_ctrl_reg.g_plain.q_q", 0, (1,), 200),
            # The engine's StIdle (0) -> 3, no state_e encoding (bits 1:0 of
            # its control register; the filter's eight states fill its 3 bits):
            # the bound checker stops the simulation.
            (base.site("u_engine.u_ctrl_reg.g_plain.q_q"), 0, (0, 1), 0),
        ],
        tmp_path,
    )
    assert got == [
        Outcome.MASKED,
        Outcome.LATENT,
        Outcome.SDC,
        Outcome.MASKED,
        Outcome.HANG,
        Outcome.CRASH,
    ]


def test_hardened_variant_detects(hardened: Built, tmp_path: Path) -> None:
    """detected_corrected and detected_uncorrectable on the hardened variant.

    REQ-FI-4, REQ-HARD-4, REQ-HARD-6.
    """
    ram = _ram(hardened)
    assert hardened.table.sites[ram].width == 25 * 80  # 25 (80,72) lanes
    w5 = _first_write(hardened, ram, 5)
    copy = hardened.site("u_filter.u_ctrl_reg.g_tmr.q1_q")
    got = _outcomes(
        hardened,
        [
            # One bit of a stored codeword: SECDED corrects it when the word
            # is read (by match_tx, the engine or the scrubber).
            (ram, 5, (3,), w5),
            # Two adjacent bits of one 80-bit lane: detected, not correctable.
            (ram, 5, (3, 4), w5),
            # One of three copies of the filter's state (bit 0 of its control
            # register): outvoted, repaired.
            (copy, 0, (0,), 500),
            # The same upset that is an SDC on the base variant's unused word
            # is found by the scrubber here.
            (ram, 2 * LIMIT_MAX - 1, (5,), 100),
        ],
        tmp_path,
    )
    assert got == [
        Outcome.DETECTED_CORRECTED,
        Outcome.DETECTED_UNCORRECTABLE,
        Outcome.DETECTED_CORRECTED,
        Outcome.DETECTED_CORRECTED,
    ]


def test_early_decisions_equal_full_runs(base: Built, hardened: Built, tmp_path: Path) -> None:
    """Every early decision (checkpoint convergence, dead or frozen RAM words,
    correction counters) equals what the full run decides (REQ-FI-5)."""
    from siftqual.fault_injection import simulator
    from siftqual.fault_injection.classify import hang_bound
    from siftqual.fault_injection.faults import generate

    for b, n in ((base, 40), (hardened, 24)):
        flops = [s for s in b.table.sites if s.kind == "ff"]
        drawn = generate(flops, n // 2, b.golden.cycles, seed=3) + generate(
            b.table.sites, n - n // 2, b.golden.cycles, seed=4
        )
        index = {s.path: i for i, s in enumerate(b.table.sites)}
        faults = [
            FaultLine(i, index[f.site], f.word, f.bits, f.cycle)
            for i, f in enumerate(drawn)
            if b.binaries[f.site].exe == b.binaries[b.table.sites[0].path].exe
        ]
        binary = b.binaries[b.table.sites[0].path]
        bound = hang_bound(b.golden.cycles)
        args = (MATCH, binary, b.stimulus, b.golden_file, faults, tmp_path, bound)
        fast = {r.fault_id: r for r in simulator.inject(*args, True)}
        full = {r.fault_id: r for r in simulator.inject(*args, False)}
        assert sum(r.early for r in fast.values()) > len(faults) // 3
        assert not any(r.early for r in full.values())
        for f in faults:
            got = classify(fast[f.fault_id], b.golden.registers)
            want = classify(full[f.fault_id], b.golden.registers)
            assert got == want, (b.table.variant, b.table.sites[f.site].path, f)
