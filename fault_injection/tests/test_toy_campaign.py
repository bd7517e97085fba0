"""A block outside the checkout is a campaign choice with nothing in fault_injection/ touched.

A toy block (a pointer, a RAM and an output register) in a temporary tree,
found through SIFTQUAL_BLOCK_PATH, with a campaign plugin of a dozen lines on
PYTHONPATH: ``siftqual campaign --block toy`` offers it, enumerates its sites
with its own class rules and its parameters from its workload, and refuses a
variant it has not (REQ-FI-1, REQ-SYS-2).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from siftqual.ground.paths import BLOCK_PATH_ENV

#: Runs Yosys on the toy: the sim tier.
pytestmark = pytest.mark.sim

TOY_SV = """\
// A toy block for the campaign engine's tests: a write pointer, a RAM, a read register.
module toy_top #(
  parameter int unsigned W = 8
) (
  input  logic       clk_i,
  input  logic       rst_ni,
  input  logic       en_i,
  input  logic [7:0] d_i,
  output logic [7:0] q_o
);
  logic [7:0] mem [W];
  logic [$clog2(W)-1:0] ptr_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) ptr_q <= '0;
    else if (en_i) ptr_q <= ptr_q + 1'b1;
  end
  always_ff @(posedge clk_i) begin
    if (en_i) mem[ptr_q] <= d_i;
    q_o <= mem[ptr_q];
  end
endmodule
"""
TOY_CORE = """\
CAPI=2:
name: siftqual:fitoy:top:0.1
filesets:
  rtl:
    files: [rtl/toy_top.sv]
    file_type: systemVerilogSource
targets:
  default:
    filesets: [rtl]
    toplevel: toy_top
"""
TOY_BLOCK = """\
name: fitoy
title: a toy RAM
core: siftqual:fitoy:top
parameters: {W: 4}
fault_sites:
  - ["mem", memory, toy_ram]
  - ["ptr_q", control, toy_pointer]
  - ["*", descriptor, toy_data]
plugins:
  campaign: fitoy_campaign
"""
TOY_PLUGIN = """\
from dataclasses import dataclass

from siftqual.fault_injection.plugin import CampaignPlugin
from siftqual.fault_injection.workload import PanWorkload


@dataclass(frozen=True)
class ToyWorkload(PanWorkload):
    width: int = 16
    height: int = 8


class Plugin(CampaignPlugin):
    Workload = ToyWorkload
    HARNESS_CORE = "siftqual:fitoy:top"
"""


@pytest.fixture
def env(tmp_path: Path) -> dict[str, str]:
    """The environment of a command that sees the toy block and its plugin."""
    d = tmp_path / "blocks" / "fitoy"
    (d / "rtl").mkdir(parents=True)
    (d / "rtl" / "toy_top.sv").write_text(TOY_SV)
    (d / "fitoy.core").write_text(TOY_CORE)
    (d / "block.yaml").write_text(TOY_BLOCK)
    py = tmp_path / "py"
    py.mkdir()
    (py / "fitoy_campaign.py").write_text(TOY_PLUGIN)
    path = os.pathsep.join([str(py), os.environ.get("PYTHONPATH", "")])
    return {**os.environ, BLOCK_PATH_ENV: str(d.parent), "PYTHONPATH": path}


def campaign(env: dict[str, str], *args: str) -> subprocess.CompletedProcess[str]:
    cmd = [sys.executable, "-m", "siftqual.cli", "campaign", "--block", "fitoy", *args]
    return subprocess.run(cmd, capture_output=True, text=True, env=env)


def test_toy_sites_by_its_own_rules(env: dict[str, str]) -> None:
    """Its sites come from its netlist at W = its workload's width, classed by its rules."""
    r = campaign(env, "--list-sites")
    assert r.returncode == 0, r.stderr
    rows = {line.split()[0]: line.split()[1:] for line in r.stdout.splitlines()[1:-1]}
    assert rows["mem"][:4] == ["8", "16", "memory", "toy_ram"]  # W 16 words of 8 bits
    assert rows["ptr_q"][:4] == ["4", "1", "control", "toy_pointer"]
    assert rows["q_o"][2:4] == ["descriptor", "toy_data"]
    assert r.stdout.splitlines()[-1] == "3 sites, 140 bits"


def test_toy_refuses_what_it_has_not(env: dict[str, str]) -> None:
    """A variant the block has not: one line, status 2."""
    r = campaign(env, "--variant", "hardened", "--list-sites")
    assert r.returncode == 2 and "one variant" in r.stderr.strip().splitlines()[-1]
