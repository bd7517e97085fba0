"""Synthesis in parts (siftqual/synth_parts.py): black boxes, their instances, the sums.

One real Yosys run on a two-instance design checks that the commands
:func:`script` writes are what Yosys and yosys-slang take (a black box used
with parameters is refused unless they are unset) and that the instances
are read back with their parameters; the rest is arithmetic.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from siftqual.ground.toolchain import run_yosys
from siftqual.synth import FLOWS, _cells, block_parts, declared_parameters
from siftqual.synth_parts import DUMP, compose, read_instances, script

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

_DESIGN = """
module leaf #(parameter int unsigned N = 4, localparam int unsigned M = N + 1) (
  input logic clk, input logic [N-1:0] a, output logic [N-1:0] q);
  always_ff @(posedge clk) q <= q + a + N'(M);
endmodule
module two (input logic clk, input logic [5:0] a, output logic [5:0] q1, q2, q3);
  logic [3:0] n1, n2;
  leaf #(.N(4)) u1 (.clk, .a(a[3:0]), .q(n1));
  leaf #(.N(4)) u2 (.clk, .a(a[3:0]), .q(n2));
  leaf #(.N(6)) u3 (.clk, .a, .q(q3));
  always_ff @(posedge clk) begin
    q1 <= 6'(n1);
    q2 <= 6'(n2);
  end
endmodule
"""


def test_black_boxes_are_read_back_with_their_parameters(tmp_path: Path) -> None:
    src = tmp_path / "two.sv"
    src.write_text(_DESIGN)
    options, commands = script("two", ["leaf"], {"leaf": ["M", "N"]})
    work = tmp_path / "work"
    run_yosys(
        f"read_slang --threads 1{options} --top two {{sources}}\n{commands}"
        f"{FLOWS['xc7k410t'].command} -top two\ntee -q -o stat.json stat -json\n",
        work,
        [src],
    )
    inst = read_instances(work / DUMP, ["leaf"])
    assert inst == {("leaf", (("M", 5), ("N", 4))): 2, ("leaf", (("M", 7), ("N", 6))): 1}
    glue = _cells(work / "stat.json")
    assert glue["leaf"] == 3 and glue["FDRE"] == 8  # q1, q2: their top two bits are 0


def test_no_parts_leave_the_script_as_it_was() -> None:
    assert script("match_top", [], {}) == ("", "")


def test_compose_counts_each_part_per_instance() -> None:
    glue = {"LUT2": 5, "FDRE": 12}
    parts = [({"LUT2": 4, "FDRE": 4, "CARRY4": 1}, 2), ({"FDRE": 6}, 1)]
    assert compose(glue, parts) == {"CARRY4": 2, "FDRE": 12 + 8 + 6, "LUT2": 13}


def test_the_keypoint_core_is_synthesized_in_parts() -> None:
    assert block_parts("sift_core") == ("sift_engine", "sift_detect")
    # Every name an instance may carry, localparams too (unset on the black boxes).
    assert {"NR", "TagW", "BankW", "MW"} <= set(declared_parameters("sift_engine"))
    assert {"W", "K", "N", "j"} <= set(declared_parameters("sift_detect"))  # j: a genvar
    assert block_parts("match_top") == () and block_parts("sift_engine") == ()
