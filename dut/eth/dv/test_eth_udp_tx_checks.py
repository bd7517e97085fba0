"""The RTL's own checks fire: a handshake violation fails the cocotb test, an
illegal parameter fails elaboration.

The cocotb test below breaks the AXI4-Stream rule on eth_udp_tx's payload
input on purpose (a beat withdrawn before it is accepted); the wrapper
asserts that the simulation reports it as a failure, which is what makes
every other test's assertions worth having (BUILD_ARGS has ``--assert``).
"""

from __future__ import annotations

from pathlib import Path

import cocotb
import pytest
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, FallingEdge
from cocotb_tools.check_results import get_results

from siftqual.ground import sources as manifest
from siftqual.ground import toolchain
from siftqual.ground.cocotb_build import build_and_test, build_dir_for

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
SOURCES = manifest.sources("siftqual:eth:udp_tx")
TOP = "eth_udp_tx"
#: The parameters of test_eth_udp_tx's "spec" build, so the build is shared.
PARAMS = {"Ttl": 64, "MinFrameBytes": 60}


async def _offer_during_header(dut, withdraw: bool) -> None:  # noqa: ANN001
    """Offers a payload beat while the block sends the header (s_tready_o low),
    then withdraws it or holds it."""
    cocotb.start_soon(Clock(dut.clk_i, 8, unit="ns").start())
    for port in ("s_hdr_valid_i", "s_tvalid_i", "s_tlast_i", "s_tdata_i"):
        getattr(dut, port).value = 0
    dut.m_tready_i.value = 1
    dut.s_udp_payload_len_i.value = 4
    dut.rst_ni.value = 0
    await ClockCycles(dut.clk_i, 2)
    dut.rst_ni.value = 1
    await FallingEdge(dut.clk_i)
    dut.s_hdr_valid_i.value = 1
    await FallingEdge(dut.clk_i)
    dut.s_hdr_valid_i.value = 0
    # 42 header bytes go out first: the payload input is not ready meanwhile.
    dut.s_tvalid_i.value = 1
    dut.s_tdata_i.value = 0xA5
    await FallingEdge(dut.clk_i)
    await FallingEdge(dut.clk_i)
    assert not dut.s_tready_o.value, "the block took the beat: no violation"
    if withdraw:
        dut.s_tvalid_i.value = 0  # the violation
    await ClockCycles(dut.clk_i, 4)


@cocotb.test()
async def payload_held(dut) -> None:  # noqa: ANN001
    """The beat stays offered: no assertion fails."""
    await _offer_during_header(dut, withdraw=False)


@cocotb.test()
async def payload_withdrawn(dut) -> None:  # noqa: ANN001
    """The beat is withdrawn before it is accepted: SHold_A stops the simulation."""
    await _offer_during_header(dut, withdraw=True)


def _run(testcase: str) -> tuple[int, int]:
    return build_and_test(
        TOP,
        SOURCES,
        Path(__file__).stem,
        DV,
        parameters=PARAMS,
        testcase=testcase,
        results_name=f"results-{testcase}.xml",
    )


def test_handshake_violation_fails_the_test(capfd: pytest.CaptureFixture[str]) -> None:
    """A withdrawn AXI4-Stream beat is reported by the RTL's assertion and fails the
    cocotb test; the same bench holding the beat passes, so the assertion is what
    fails it."""
    assert _run("payload_held") == (1, 0)
    capfd.readouterr()
    # The simulator stops at the failed assertion: the runner reports the exit.
    with pytest.raises(RuntimeError):
        _run("payload_withdrawn")
    assert "Assertion failed in eth_udp_tx.SHold_A" in capfd.readouterr().out
    results = build_dir_for(TOP, PARAMS) / "results-payload_withdrawn.xml"
    assert get_results(results) == (1, 1)


@pytest.mark.parametrize(
    ("top", "param", "message"),
    [
        ("eth_udp_tx", "Ttl=256", "Ttl 256 does not fit"),
        ("match_top", "LimitMax=48", "LimitMax 48 is not a power of two"),
        ("match_top", "P=3", "P 3 is not a power of two"),
    ],
)
def test_illegal_parameter_fails_elaboration(top: str, param: str, message: str) -> None:
    """The parameter limits siftqual checks (synth check_shape) are elaboration
    errors of the RTL itself."""
    core = "siftqual:eth:udp_tx" if top == "eth_udp_tx" else manifest.MATCH_TOP
    srcs = [str(p) for p in manifest.sources(core)]
    r = toolchain.run_verilator(["--lint-only", "--top-module", top, f"-G{param}", *srcs])
    assert r.returncode != 0 and message in r.stderr, r.stderr[-2000:]
