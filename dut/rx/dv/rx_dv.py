"""Bench of gvsp_rx: stimulus as events, the model's run of it, a cycle driver, the checks.

A stimulus is a list of events in input order: :class:`Frame` (one Ethernet
frame, optionally flagged bad by the MAC, after some idle cycles) and
:class:`Eos` (the end-of-stream strobe, REQ-RX-17).  :func:`model_run` gives
the reference model's frames and counters for it; :class:`Bench` drives it
into the DUT one byte per clock and collects the DUT's frames and counters,
checking the stream rules on the way (REQ-RX-18: ``s_tready_o`` never low
inside a frame); :func:`compare` reports the first difference.

The driver is one coroutine with one trigger per clock: at each falling edge
it samples the outputs (registered, settled since the rising edge) and
``s_tready_o`` (a function of registers only, so it is what the next rising
edge sees), then drives the inputs for that edge.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, fields
from typing import Any

import cocotb
import numpy as np
from cocotb.triggers import Edge, FallingEdge

from siftqual.camera.camera import GvspCamera
from siftqual.camera.capture import builtin_image
from siftqual.camera.faults import apply_faults
from siftqual.camera.fit import fit_image
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.dut.dv import build, diff, watchdog
from siftqual.ground import sources as manifest
from siftqual.model.config import PipelineConfig
from siftqual.model.gvsp_rx import GvspReceiver, counters_dict
from siftqual.model.types import RxCounters, RxFrame

TOP = "gvsp_rx"
SRCS = manifest.sources("siftqual:rx:gvsp")
#: The small sensor of the block tests: 8 KiB per frame.
W, H = 128, 64
PARAMS = {"W": W, "H": H}
#: Counter names in cnt_o order (RxCounters, rx_mac_error last).
COUNTERS = tuple(f.name for f in fields(RxCounters))
#: Images of the clean and fault tests (scikit-image bundled, no download).
IMAGES = ("astronaut", "camera", "coffee", "chelsea", "rocket", "coins")
INPUTS = ("s_tdata_i", "s_tvalid_i", "s_tlast_i", "s_tuser_i", "eos_i")


@dataclass
class Frame:
    """One Ethernet frame of the input (no FCS)."""

    data: bytes
    user: bool = False  #: the MAC's bad-frame flag, with the tlast beat (REQ-RX-16)
    gap: int = 0  #: idle cycles before its first byte
    #: beats before which the source leaves tvalid low for a cycle (not a MAC's habit)
    holes: frozenset[int] = frozenset()


@dataclass
class Eos:
    """The end-of-stream pulse, ``at`` cycles after the previous frame's tlast beat."""

    at: int = 0


Event = Frame | Eos


def config(**changes: Any) -> PipelineConfig:
    """The block tests' configuration (128 x 64) with ``changes``."""
    return PipelineConfig(width=W, height=H).replace(**changes)


def mosaics(cfg: PipelineConfig, n: int, first: int = 0) -> list[np.ndarray]:
    """``n`` BayerRG8 mosaics of real pictures fitted to the sensor (REQ-CAM-1, 2)."""
    out = []
    for k in range(first, first + n):
        key = (IMAGES[k % len(IMAGES)], cfg.width, cfg.height)
        if key not in _MOSAICS:
            img = builtin_image(key[0])
            if img.ndim == 2:
                img = np.stack([img] * 3, axis=-1)
            fitted = fit_image(np.ascontiguousarray(img[..., :3]), cfg.width, cfg.height)
            _MOSAICS[key] = mosaic_rggb(fitted)
        out.append(_MOSAICS[key])
    return out


_MOSAICS: dict[tuple[str, int, int], np.ndarray] = {}


def blocks(
    cfg: PipelineConfig,
    payload: int,
    images: Sequence[np.ndarray],
    faults: dict[int, Sequence[str]] | None = None,
    seed: int = 0,
    **camera: Any,
) -> list[list[bytes]]:
    """The camera's Ethernet frames per image (REQ-CAM-3), faults applied (REQ-CAM-4)."""
    cam = GvspCamera(cfg, payload_size=payload, **camera)
    out = []
    for k, m in enumerate(images):
        pkts = cam.block(m)
        names = (faults or {}).get(k, ())
        if names:
            pkts = apply_faults(names, pkts, np.random.default_rng([seed, k]))
        out.append(pkts)
    return out


def frames(packets: Iterable[bytes], gap: int = 0) -> list[Event]:
    """Events for ``packets`` with ``gap`` idle cycles before each."""
    return [Frame(p, gap=gap) for p in packets]


def model_run(
    cfg: PipelineConfig, events: Iterable[Event], rx: GvspReceiver | None = None
) -> tuple[list[RxFrame], dict[str, int]]:
    """The reference model's frames and counters for ``events`` (REQ-RX-1..17)."""
    rx = rx or GvspReceiver(cfg)
    out: list[RxFrame] = []
    for ev in events:
        if isinstance(ev, Frame):
            out += rx.feed(ev.data, mac_error=ev.user)
        else:
            out += rx.finish()
    return out, counters_dict(rx.counters)


def cycles(events: Sequence[Event], n_frames: int, cfg: PipelineConfig) -> int:
    """Cycles the stimulus should take at most: its bytes, gaps and W*H per frame out."""
    n_in = sum(len(e.data) + e.gap + 4 for e in events if isinstance(e, Frame))
    return n_in + n_frames * cfg.width * cfg.height + 16 * len(events)


@dataclass
class Stats:
    """What the driver saw."""

    cycles: int = 0
    stall_between: int = 0  #: cycles a first beat waited for s_tready_o
    stall_max: int = 0  #: longest such wait
    #: longest run of such cycles with no pixel out (the receiver not delivering)
    stall_quiet_max: int = 0
    first_pixel: list[int] = field(default_factory=list)  #: cycle of each sof
    eof_cycle: list[int] = field(default_factory=list)  #: cycle of each eof
    tlast_cycle: list[int] = field(default_factory=list)  #: cycle of each tlast beat


class Bench:
    """Drives events into gvsp_rx and collects its frames; one trigger per clock.

    The strobes that change seldom (``m_valid_o``, ``m_sof_o``, ``m_eof_o``,
    ``s_tready_o``) are mirrored by value-change monitors instead of being
    read every clock, which keeps the bench near the cost of its one trigger
    per clock; the mirror holds at a falling edge what the signal is then.
    """

    MIRRORED = ("m_valid_o", "m_sof_o", "m_eof_o", "s_tready_o")

    def __init__(self, dut: Any, cfg: PipelineConfig) -> None:
        self.dut = dut
        self.cfg = cfg
        self.wh = cfg.width * cfg.height
        self.clk = dut.clk_i
        self.fall = FallingEdge(dut.clk_i)
        self.tdata, self.tvalid = dut.s_tdata_i, dut.s_tvalid_i
        self.tlast, self.tuser = dut.s_tlast_i, dut.s_tuser_i
        self.eos = dut.eos_i
        self.m_data = dut.m_data_o
        self.mirror: dict[str, int] = {}
        for name in self.MIRRORED:
            self.mirror[name] = 0
            cocotb.start_soon(self._watch(name))
        self.frames: list[RxFrame] = []
        self.stats = Stats()
        self.cycle = 0
        self._pix = bytearray()
        self._meta: tuple[int, int] | None = None
        self.program(cfg)

    async def _watch(self, name: str) -> None:
        sig = getattr(self.dut, name)
        self.mirror[name] = int(sig.value)
        while True:
            await Edge(sig)
            self.mirror[name] = int(sig.value)

    def resync(self) -> None:
        """Read the mirrored strobes anew (after a reset, when they may change unseen)."""
        for name in self.MIRRORED:
            self.mirror[name] = int(getattr(self.dut, name).value)

    def program(self, cfg: PipelineConfig) -> None:
        """Drive the configuration inputs (REQ-SYS-3 registers of the receiver)."""
        self.cfg = cfg
        self.dut.cfg_udp_port_i.value = cfg.rx_udp_port
        self.dut.cfg_max_payload_i.value = cfg.rx_max_payload

    def _meta_now(self) -> tuple[int, int]:
        return int(self.dut.m_frame_count_o.value), int(self.dut.m_block_id_o.value)

    def _sample(self) -> None:
        """At a falling edge: the pixel on the outputs, if any (REQ-RX-13)."""
        mir = self.mirror
        if not mir["m_valid_o"]:
            assert not (mir["m_sof_o"] or mir["m_eof_o"]), f"cycle {self.cycle}: sof/eof alone"
            return
        if mir["m_sof_o"]:
            assert self._meta is None, f"cycle {self.cycle}: sof inside a frame"
            self._meta = self._meta_now()
            self.stats.first_pixel.append(self.cycle)
        assert self._meta is not None, f"cycle {self.cycle}: a pixel outside a frame"
        self._pix.append(int(self.m_data.value))
        n = len(self._pix)
        eof = mir["m_eof_o"]
        assert bool(eof) == (n == self.wh), f"cycle {self.cycle}: eof {eof} at pixel {n}"
        if eof:
            meta = self._meta_now()
            assert meta == self._meta, f"frame_count/block_id {meta} at eof, {self._meta} at sof"
            flags = int(self.dut.m_flags_o.value)
            bayer = np.frombuffer(bytes(self._pix), np.uint8).reshape(self.cfg.height, -1)
            self.frames.append(RxFrame(meta[0], meta[1], flags, bayer))
            self.stats.eof_cycle.append(self.cycle)
            self._pix = bytearray()
            self._meta = None

    def cut(self) -> None:
        """A reset: the frame being delivered is abandoned."""
        self._pix = bytearray()
        self._meta = None

    async def step(self) -> None:
        """One clock: to the next falling edge, and sample there."""
        await self.fall
        self.cycle += 1
        self._sample()

    async def run(self, events: Sequence[Event], drain: bool = True, cut_at: int = -1) -> None:
        """Drive ``events`` at line rate (gaps as given); then, with ``drain``, wait for idle.

        With ``cut_at`` >= 0 the last frame stops after that many beats (the
        caller resets the DUT there); its tlast is never driven.
        """
        eos_at: list[int] = []  # pending end-of-stream pulse cycles
        last_end = self.cycle
        idx = 0
        data: bytes = b""
        k = 0  # next beat of the current frame
        wait = 0  # idle cycles still before the current frame
        user = False
        active = False
        eos_on = tvalid_on = tlast_on = tuser_on = False
        wait_run = quiet_run = 0
        holes: frozenset[int] = frozenset()
        while True:
            # Take events until a frame is current.
            while not active and idx < len(events):
                ev = events[idx]
                idx += 1
                if isinstance(ev, Eos):
                    eos_at.append(max(last_end + ev.at, self.cycle + 1))
                else:
                    data, user, wait, k, active = ev.data, ev.user, ev.gap, 0, True
                    holes = ev.holes
            if not active and not eos_at:
                break
            await self.step()
            cyc = self.cycle
            ready = self.mirror["s_tready_o"]
            want_eos = bool(eos_at) and eos_at[0] <= cyc
            if want_eos != eos_on:
                self.eos.value = int(want_eos)
                eos_on = want_eos
            if want_eos:
                eos_at.pop(0)
            offer = active and wait == 0
            if active and wait:
                wait -= 1
            if offer and k in holes:
                holes = holes - {k}
                offer = False
            if offer:
                if k > 0:
                    assert ready, f"cycle {cyc}: s_tready_o low inside a frame (beat {k})"
                elif not ready:
                    st = self.stats
                    st.stall_between += 1
                    wait_run += 1
                    quiet_run = 0 if self.mirror["m_valid_o"] else quiet_run + 1
                    st.stall_max = max(st.stall_max, wait_run)
                    st.stall_quiet_max = max(st.stall_quiet_max, quiet_run)
                else:
                    wait_run = quiet_run = 0
                self.tdata.value = data[k]
                last = k == len(data) - 1
                if last != tlast_on:
                    self.tlast.value = int(last)
                    tlast_on = last
                if (last and user) != tuser_on:
                    tuser_on = last and user
                    self.tuser.value = int(tuser_on)
                if ready:
                    k += 1
                    if last:
                        assert not eos_at or eos_at[0] > cyc, "an end of stream after its frame"
                        active = False
                        last_end = cyc
                        self.stats.tlast_cycle.append(cyc)
                        # An end of stream in the tlast cycle itself.
                        while idx < len(events) and isinstance(events[idx], Eos):
                            if events[idx].at:
                                break
                            idx += 1
                            self.eos.value = 1
                            eos_on = True
                    elif k == cut_at and idx == len(events):
                        active = False
            if offer != tvalid_on:
                self.tvalid.value = int(offer)
                tvalid_on = offer
        await self.step()
        for name in ("s_tvalid_i", "s_tlast_i", "s_tuser_i", "eos_i"):
            getattr(self.dut, name).value = 0
        if drain:
            await self.drain()

    async def drain(self) -> None:
        """Clock until the receiver is idle (busy_o low for a few cycles)."""
        quiet = 0
        while quiet < 4:
            await self.step()
            quiet = 0 if int(self.dut.busy_o.value) else quiet + 1
        self.stats.cycles = self.cycle

    def counters(self) -> dict[str, int]:
        """cnt_o as a dict in RxCounters order (REQ-RX-15)."""
        v = int(self.dut.cnt_o.value)
        return {name: (v >> (32 * i)) & 0xFFFF_FFFF for i, name in enumerate(COUNTERS)}


def compare(
    expected: tuple[list[RxFrame], dict[str, int]],
    frames_got: Sequence[RxFrame],
    counters_got: dict[str, int],
    what: str,
) -> None:
    """Every frame (frame_count, block_id, flags, every pixel) and every counter equal."""
    exp_frames, exp_counters = expected
    bad = {k: (counters_got[k], v) for k, v in exp_counters.items() if counters_got[k] != v}
    assert not bad, f"{what}: counters differ (got, model): {bad}"
    assert len(frames_got) == len(exp_frames), (
        f"{what}: {len(frames_got)} frames, model {len(exp_frames)}"
    )
    for n, (e, g) in enumerate(zip(exp_frames, frames_got, strict=True)):
        head = (g.frame_count, g.block_id, g.flags)
        want = (e.frame_count, e.block_id, e.flags)
        assert head == want, (
            f"{what}: frame {n} (frame_count, block_id, flags) {head}, model {want}"
        )
        msg = diff.arrays(e.bayer, g.bayer, f"{what}: frame {n} bayer")
        assert msg is None, msg


def params() -> dict[str, int]:
    """The build's parameters inside a test."""
    return {**PARAMS, **build.params()}


@dataclass
class Group:
    """Events checked together: after them the DUT equals the model, cumulatively."""

    name: str
    events: list[Event]
    cfg: PipelineConfig | None = None  #: configuration driven before the group


async def check_groups(bench: Bench, groups: Sequence[Group]) -> None:
    """Run ``groups`` one after the other; after each, frames and counters equal the model's.

    States the test's watchdog bound from the model's run of all the groups.
    """
    rx = GvspReceiver(bench.cfg)
    expected: list[tuple[list[RxFrame], dict[str, int]]] = []
    frames_so_far: list[RxFrame] = []
    for g in groups:
        if g.cfg is not None:
            rx.cfg = g.cfg  # the model reads its registers per packet, as the RTL samples them
        out, counters = model_run(rx.cfg, g.events, rx)
        frames_so_far = frames_so_far + out
        expected.append((frames_so_far, counters))
    total = sum(cycles(g.events, 0, bench.cfg) for g in groups)
    total += len(frames_so_far) * bench.wh
    watchdog.expect(watchdog.bound(total), f"{len(groups)} groups of events")
    for g, exp in zip(groups, expected, strict=True):
        if g.cfg is not None:
            bench.program(g.cfg)
        await bench.run(g.events)
        compare(exp, bench.frames, bench.counters(), g.name)
