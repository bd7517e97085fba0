"""Build ``match_tb_top`` (the fast transport's testbench top) with the cocotb runner.

The C side is compiled into the Verilator executable and exported with
``-rdynamic``, so :mod:`.bridge` finds the very same queues the DPI calls use
through ``ctypes.CDLL(None)`` (one instance by construction: there is no
shared library that a second loader could map again).  Only the tb top's
control signals are opened to VPI (``--no-public-flat-rw`` and a control
file), so Verilator optimises the DUT as in the plain C++ harness.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path
from typing import Any

from siftqual.ground import sources as manifest
from siftqual.ground.cocotb_build import build_lock
from siftqual.ground.paths import REPO_ROOT
from siftqual.ground.toolchain import SIM_CHECK_ARGS, verilator_env, verilator_version

HERE = Path(__file__).resolve().parent
TB_TOP = "match_tb_top"
CORE = "siftqual:dv:fastpath"
(C_SRC,) = manifest.cpp_sources(CORE)
BUILD_ROOT = REPO_ROOT / "build" / "sim"

#: The tb top's signals Python may touch (the rest stays optimised).
VPI_SIGNALS = ("clk_i", "rst_ni", "cycles", "frames_done", "reads_done", "src_empty")

#: Same optimisation as siftqual.dut.match.dv.match_harness.build, plus --timing for the SV
#: clock, and the checks of every simulation build (assertions, parameter checks).
BUILD_ARGS = [
    "--no-public-flat-rw",
    "--timing",
    "-O3",
    "--x-assign",
    "fast",
    "--x-initial",
    "fast",
    *SIM_CHECK_ARGS,
    "-CFLAGS",
    "-O2",
    # The wheel's verilated.mk was configured without coroutine flags, which
    # --timing needs (g++ 12 defaults to C++17).
    "-CFLAGS",
    "-std=gnu++20 -fcoroutines",
    "-LDFLAGS",
    "-rdynamic",
]


def _vlt_text() -> str:
    text = "`verilator_config\n" + f'public -module "{TB_TOP}"\n'
    for sig in VPI_SIGNALS:
        text += f'public_flat_rw -module "{TB_TOP}" -var "{sig}"\n'
    return text


def sources() -> list[Path]:
    """HDL sources in compile order: the RTL (packages first), then the tb top."""
    return manifest.sources(CORE)


def build_dir(limit_max: int = 4096, ways: int = 1) -> Path:
    """Where the build for these parameters lives (keyed by every input's content)."""
    h = hashlib.sha256()
    for p in [*sources(), C_SRC]:
        h.update(p.name.encode() + p.read_bytes())
    h.update(f"{limit_max}/{ways}/{verilator_version()}/{BUILD_ARGS}/{_vlt_text()}".encode())
    return BUILD_ROOT / f"fastpath-{h.hexdigest()[:12]}"


def runner(limit_max: int = 4096, ways: int = 1) -> Any:
    """A cocotb Verilator runner on which the build for these parameters has run.

    ``runner(...).test(hdl_toplevel=TB_TOP, build_dir=build_dir(...), ...)`` runs
    tests; cocotb's runner only tests after ``build`` on the same object, and a
    build with unchanged inputs only re-verilates (make finds nothing to do).
    """
    from cocotb_tools.runner import get_runner

    out = build_dir(limit_max, ways)
    out.mkdir(parents=True, exist_ok=True)
    vlt = out / "ports.vlt"
    if not vlt.exists() or vlt.read_text() != _vlt_text():  # rewriting forces a rebuild
        vlt.write_text(_vlt_text())
    os.environ.update(verilator_env())
    r = get_runner("verilator")
    with build_lock(out):  # pytest workers may build the same shape at once
        r.build(
            sources=[vlt, *sources()],
            hdl_toplevel=TB_TOP,
            build_dir=out,
            parameters={"LimitMax": limit_max, "P": ways},
            build_args=[*BUILD_ARGS, str(C_SRC)],
            timescale=("1ns", "1ps"),
        )
    return r


def build(limit_max: int = 4096, ways: int = 1) -> Path:
    """Build (or bring up to date) the fast-path simulator; its build directory."""
    runner(limit_max, ways)
    return build_dir(limit_max, ways)
