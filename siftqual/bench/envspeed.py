"""Speed of the pyuvm environment's fast transport against the plain C++ harness.

The same DUT (``match_top``, LimitMax 4096) and the same stimulus
(:func:`siftqual.bench.match.workload`, programmed as in ``rtl.py``) run

* in the plain Verilator C++ harness (:mod:`siftqual.dut.match.dv.match_harness`), and
* under cocotb through ``uvm_env/fastpath`` (SV clock, DPI-C source and sink,
  Python waking once per output frame),

and each reports simulated cycles per wall-clock second.  The cocotb run's
cycles come from the tb top's cycle counter; its wall time is that of the
simulator process (start to exit, Python and cocotb start-up included,
builds excluded).  ``in_test`` figures leave the start-up out: cycles and
time from the cocotb test's first to last statement.  Target: fast/plain
>= 0.5 (printed as PASS/FAIL, not asserted).

This module is also the cocotb test module of both runs (:func:`fast_stream`,
:func:`signal_per_clock`).
"""

from __future__ import annotations

import json
import os
import resource
import time
from pathlib import Path
from typing import Any

import cocotb

from siftqual.ground.paths import REPO_ROOT

LIMIT_MAX = 4096
TARGET_RATIO = 0.5
#: Carries the run's parameters into the cocotb process and names its result file.
ENV = "SQ_ENVSPEED"
WORK = REPO_ROOT / "build" / "bench" / "envspeed"
#: The bench's test functions assert nothing, so pytest's assertion rewriting
#: (about 0.1 s of every simulator start) is switched off for them.
SIM_ENV = {"COCOTB_REWRITE_ASSERTION_FILES": ""}


@cocotb.test()
async def fast_stream(dut: Any) -> None:
    """The benchmark's fast run: program, push every beat, take the expected frames."""
    from siftqual.uvm_env.fastpath.bridge import FastPath

    # The stimulus comes encoded from measure(): this process imports no model,
    # so its start-up is cocotb's own.
    t0 = time.perf_counter()
    p = json.loads(os.environ[ENV])
    fp = FastPath(dut)
    await fp.reset()
    c0 = fp.cycles()
    for addr, value in p["writes"]:
        fp.reg.write(addr, value)
    fp.src.push_encoded(Path(p["beats"]).read_bytes())
    frames = [await fp.eth.frame() for _ in range(p["n_frames"])]
    out = Path(p["out"])
    out.with_suffix(".frames").write_bytes(
        b"".join(len(f).to_bytes(4, "little") + f for f in frames)
    )
    t1 = time.perf_counter()
    c1 = fp.cycles()
    stamps = {"t_start": time.time() - (t1 - t0), "t_end": time.time(), "t_process": _started()}
    out.write_text(
        json.dumps({"cycles": c1, "in_test_cycles": c1 - c0, "in_test_s": t1 - t0, **stamps})
    )


def _started() -> float:
    """This process's start (epoch seconds), from /proc: where start-up time goes."""
    try:
        ticks = os.sysconf("SC_CLK_TCK")
        with open("/proc/self/stat") as f:
            start = int(f.read().rsplit(")", 1)[1].split()[19]) / ticks
        with open("/proc/uptime") as f:
            up = float(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return float("nan")
    return time.time() - (up - start)


@cocotb.test()
async def signal_per_clock(dut: Any) -> None:
    """The optional ``signal`` figure: a trivial Python driver awaiting every clock.

    It works match_top's pins from Python each cycle (the per-clock cost the
    fast transport avoids) for at most ``max_cycles`` cycles of the same stimulus.
    """
    from cocotb.clock import Clock
    from cocotb.triggers import FallingEdge, Timer

    t0 = time.perf_counter()
    p = json.loads(os.environ[ENV])
    cocotb.start_soon(Clock(dut.clk_i, 10, unit="ns").start())
    dut.rst_ni.value = 0
    dut.kp_valid_i.value = 0
    dut.reg_we_i.value = 0
    dut.eth_tready_i.value = 1
    await Timer(12, unit="ns")
    dut.rst_ni.value = 1
    await FallingEdge(dut.clk_i)
    cycles = 0
    for addr, value in p["writes"]:
        dut.reg_we_i.value, dut.reg_addr_i.value, dut.reg_wdata_i.value = 1, addr, value
        await FallingEdge(dut.clk_i)
        cycles += 1
    dut.reg_we_i.value = 0
    from siftqual.uvm_env.fastpath.bridge import BEAT_BYTES

    raw = Path(p["beats"]).read_bytes()
    frames, cur, k = 0, bytearray(), 0
    n_beats = len(raw) // BEAT_BYTES
    while cycles < p["max_cycles"] and frames < p["n_frames"]:
        if k < n_beats:
            beat = raw[k * BEAT_BYTES : (k + 1) * BEAT_BYTES]
            dut.kp_valid_i.value = 1
            dut.kp_kind_i.value = beat[0]
            dut.kp_score_i.value = int.from_bytes(beat[1:3], "little")
            dut.kp_data_i.value = int.from_bytes(beat[3:], "big")
        else:
            dut.kp_valid_i.value = 0
        fire = k < n_beats and int(dut.kp_ready_o.value)
        if int(dut.eth_tvalid_o.value):
            cur.append(int(dut.eth_tdata_o.value))
            if int(dut.eth_tlast_o.value):
                frames, cur = frames + 1, bytearray()
        await FallingEdge(dut.clk_i)
        cycles += 1
        k += bool(fire)
    t1 = time.perf_counter()
    Path(p["out"]).write_text(json.dumps({"in_test_cycles": cycles, "in_test_s": t1 - t0}))


def _signal_runner(ways: int) -> tuple[Any, Path]:
    """match_top alone, ports open to VPI, built like the plain harness."""
    import hashlib

    from cocotb_tools.runner import get_runner

    from siftqual.ground import sources as manifest
    from siftqual.ground.toolchain import verilator_env

    srcs = manifest.sources(manifest.MATCH_TOP)
    h = hashlib.sha256(f"{LIMIT_MAX}/{ways}".encode())
    for src in srcs:
        h.update(src.read_bytes())
    out = REPO_ROOT / "build" / "sim" / f"envspeed-signal-{h.hexdigest()[:12]}"
    out.mkdir(parents=True, exist_ok=True)
    vlt = out / "ports.vlt"
    text = '`verilator_config\npublic -module "match_top"\n' + "".join(
        f'public_flat_rw -module "match_top" -var "{pat}"\n' for pat in ("*_i", "*_ni", "*_o")
    )
    if not vlt.exists() or vlt.read_text() != text:
        vlt.write_text(text)
    os.environ.update(verilator_env())
    r = get_runner("verilator")
    r.build(
        sources=[vlt, *srcs],
        hdl_toplevel="match_top",
        build_dir=out,
        parameters={"LimitMax": LIMIT_MAX, "P": ways},
        build_args=[
            "--no-public-flat-rw",
            "-O3",
            "--x-assign",
            "fast",
            "--x-initial",
            "fast",
            "-Wno-fatal",
            "-CFLAGS",
            "-O2",
        ],
    )
    return r, out


def _child_cpu() -> float:
    """User + system CPU seconds of the finished child processes so far."""
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _read_frames(path: Path) -> list[bytes]:
    data, i, frames = path.read_bytes(), 0, []
    while i < len(data):
        n = int.from_bytes(data[i : i + 4], "little")
        frames.append(data[i + 4 : i + 4 + n])
        i += 4 + n
    return frames


def measure(
    features: int = 490, frames: int = 3, ways: int = 1, signal_cycles: int = 20_000
) -> dict[str, Any]:
    """Both runs on one workload; cycles per wall second of each and their ratio.

    ``signal_cycles > 0`` adds the optional per-clock Python figure over that
    many cycles of the same stimulus (the whole run would take minutes).
    """
    from siftqual.bench.match import workload
    from siftqual.dut.match.dv import match_harness as harness
    from siftqual.model.config import PipelineConfig
    from siftqual.model.match_core import MatchCore
    from siftqual.model.tx_fields import first_difference
    from siftqual.uvm_env.fastpath.bridge import encode_beats
    from siftqual.uvm_env.fastpath.build import TB_TOP, build_dir, runner

    cfg = PipelineConfig(width=2048, height=1088, feature_limit=features)
    beats = workload(features, frames)
    expected = MatchCore(cfg, feature_limit_max=LIMIT_MAX).feed_all(beats)
    WORK.mkdir(parents=True, exist_ok=True)

    exe = harness.build(limit_max=LIMIT_MAX, ways=ways)
    r = runner(LIMIT_MAX, ways)  # every build before any clock starts
    sig = _signal_runner(ways) if signal_cycles > 0 else None

    t0, u0 = time.perf_counter(), _child_cpu()
    res = harness.run(exe, harness.stimulus_for(beats, cfg), WORK / f"plain-{features}-P{ways}")
    plain_s, plain_cpu = time.perf_counter() - t0, _child_cpu() - u0

    out = WORK / f"fast-{features}-{frames}-P{ways}.json"
    out.unlink(missing_ok=True)
    stim = WORK / f"fast-{features}-{frames}.beats"
    stim.write_bytes(encode_beats(beats))
    params = {
        "writes": harness.config_writes(cfg),
        "beats": str(stim),
        "n_frames": len(expected),
        "out": str(out),
    }
    t0, e0, u0 = time.perf_counter(), time.time(), _child_cpu()
    r.test(
        hdl_toplevel=TB_TOP,
        test_module="siftqual.bench.envspeed",
        testcase="fast_stream",  # cocotb matches names as regular expressions
        build_dir=build_dir(LIMIT_MAX, ways),
        test_dir=WORK,
        extra_env={ENV: json.dumps(params), **SIM_ENV},
        results_xml=str(WORK / "results.xml"),
    )
    fast_s, e1, fast_cpu = time.perf_counter() - t0, time.time(), _child_cpu() - u0
    fast = json.loads(out.read_text())
    got = _read_frames(out.with_suffix(".frames"))

    signal: dict[str, Any] | None = None
    if sig is not None:
        sout = WORK / f"signal-{features}-P{ways}.json"
        sout.unlink(missing_ok=True)
        sparams = {**params, "out": str(sout), "max_cycles": signal_cycles}
        t0 = time.perf_counter()
        sig[0].test(
            hdl_toplevel="match_top",
            test_module="siftqual.bench.envspeed",
            testcase="signal_per_clock",
            build_dir=sig[1],
            test_dir=WORK,
            extra_env={ENV: json.dumps(sparams), **SIM_ENV},
            results_xml=str(WORK / "results-signal.xml"),
        )
        signal_s = time.perf_counter() - t0
        sres = json.loads(sout.read_text())
        signal = {
            "cycles": sres["in_test_cycles"],
            "wall_s": signal_s,
            "cycles_per_s": sres["in_test_cycles"] / signal_s,
            "in_test_cycles": sres["in_test_cycles"],
            "in_test_s": sres["in_test_s"],
            "in_test_cycles_per_s": sres["in_test_cycles"] / sres["in_test_s"],
        }

    plain_rate = res.total_cycles / plain_s
    fast_rate = fast["cycles"] / fast_s
    in_test_rate = fast["in_test_cycles"] / fast["in_test_s"]
    return {
        "features": features,
        "frames": frames,
        "ways": ways,
        "ethernet_frames": len(expected),
        "plain": {
            "cycles": res.total_cycles,
            "wall_s": plain_s,
            "cycles_per_s": plain_rate,
            "cpu_s": plain_cpu,
            "bit_exact": first_difference(expected, res.packets) is None,
        },
        "fast": {
            "cycles": fast["cycles"],
            "wall_s": fast_s,
            "cycles_per_s": fast_rate,
            "cpu_s": fast_cpu,
            "in_test_cycles": fast["in_test_cycles"],
            "in_test_s": fast["in_test_s"],
            "in_test_cycles_per_s": in_test_rate,
            "bit_exact": first_difference(expected, got) is None,
            # Where the rest of wall_s went: runner to process start, process start
            # to the test (Python, cocotb, pytest imports), test end to runner return.
            "overhead_s": {
                "spawn": fast["t_process"] - e0,
                "startup": fast["t_start"] - fast["t_process"],
                "shutdown": e1 - fast["t_end"],
            },
        },
        "signal": signal,
        "ratio": fast_rate / plain_rate,
        "ratio_in_test": in_test_rate / plain_rate,
        # CPU seconds of the simulator processes: the same comparison, less
        # sensitive to other load on the machine.
        "ratio_cpu": (fast["cycles"] / fast_cpu) / (res.total_cycles / plain_cpu),
        "target_ratio": TARGET_RATIO,
        "pass": fast_rate / plain_rate >= TARGET_RATIO,
    }


def format_table(d: dict[str, Any]) -> str:
    """The figures side by side, with PASS/FAIL against the ratio target."""
    rows = [
        ("plain C++ harness", d["plain"]["cycles"], d["plain"]["wall_s"], d["plain"]),
        ("cocotb + fast path", d["fast"]["cycles"], d["fast"]["wall_s"], d["fast"]),
        ("  (in test, no start-up)", d["fast"]["in_test_cycles"], d["fast"]["in_test_s"], None),
    ]
    lines = [
        f"match_top LimitMax {LIMIT_MAX} P {d['ways']}: workload({d['features']}) x "
        f"{d['frames']} frames, {d['ethernet_frames']} Ethernet frames",
        f"CPU s: plain {d['plain']['cpu_s']:.3f}, fast {d['fast']['cpu_s']:.3f}",
        f"{'transport':26s} {'cycles':>10s} {'wall s':>8s} {'kcycles/s':>10s} {'bit-exact':>9s}",
        "-" * 67,
    ]
    for name, cycles, secs, part in rows:
        exact = "" if part is None else ("yes" if part["bit_exact"] else "NO")
        lines.append(
            f"{name:26s} {cycles:>10d} {secs:>8.3f} {cycles / secs / 1e3:>10.0f} {exact:>9s}"
        )
    if d.get("signal"):
        s = d["signal"]
        rows_sig = [
            ("cocotb + signal (partial)", s["cycles"], s["wall_s"]),
            ("  (in test, no start-up)", s["in_test_cycles"], s["in_test_s"]),
        ]
        for name, cycles, secs in rows_sig:
            lines.append(f"{name:26s} {cycles:>10d} {secs:>8.3f} {cycles / secs / 1e3:>10.0f}")
    o = d["fast"]["overhead_s"]
    lines.append(
        f"fast-path overhead outside the test: spawn {o['spawn']:.3f} s, start-up "
        f"{o['startup']:.3f} s, shutdown {o['shutdown']:.3f} s"
    )
    verdict = "PASS" if d["pass"] else "FAIL"
    lines.append(
        f"ratio fast/plain {d['ratio']:.2f} (target >= {d['target_ratio']}) {verdict}; "
        f"in test {d['ratio_in_test']:.2f}; per CPU second {d['ratio_cpu']:.2f}"
    )
    return "\n".join(lines)


if __name__ == "__main__":
    print(format_table(measure()))
