"""BlockTest: the test skeleton of every block (OpenTitan's ``dv_base_test``, in pyuvm).

One pyuvm test of a block, from reset to verdict:

1. **reset** (:meth:`BlockTest.prepare`, before ``run_test``): the cocotb entry
   point (:mod:`.dv_base_cocotb`) fills :data:`CONTEXT` with the run's settings
   (seed, transport, faults, the build's parameters) and the block's test
   class starts the clock, resets the DUT and opens its transports into it;
   ``run_test`` clears ConfigDB, so the values travel through here and
   build_phase publishes them (``transports``, ``seed``, ``fault``,
   ``fault_frame`` and the block's own, :meth:`BlockTest.configure`);
2. **stimulus** under the DV library's watchdog in simulated time
   (``dut/dv/watchdog.py``): each sequence states its bound from the model's
   run of it (:meth:`BlockTest.expect`; a design that can push back also a
   progress window, ``watchdog.watch_progress``), so a hang fails in
   simulated time scaled to the stimulus, never at a wall-clock timeout;
3. **drain** (:meth:`BlockTest.drain`): until the DUT is idle and has delivered
   what the model predicts, or quiet long enough that a missing item never
   comes (the scoreboard then names it), under a bound of its own;
4. **final** (:meth:`BlockTest.finish`): the last status reads, a few clocks for
   the monitors to publish what the last cycles delivered;
5. **checks**: the scoreboards' check_phase (bit-exact against the model) and
   the test's own ``check_phase``.
"""

from __future__ import annotations

from typing import Any, ClassVar

from cocotb.triggers import FallingEdge
from pyuvm import ConfigDB, uvm_test

from siftqual.dut.dv import watchdog

#: Filled by the cocotb entry point before ``run_test``: ``params`` (the build's),
#: ``seed``, ``transport`` (its name), ``fault``, ``fault_frame``, then by the test
#: class's :meth:`BlockTest.prepare` ``transports`` and the block's own keys.
CONTEXT: dict[str, Any] = {}
#: The keys of the environment's own bug-catching tests, published when set.
FAULT_KEYS = ("fault", "fault_frame")


class BlockTest(uvm_test):
    """Reset, stream, drain, final reads; a block's base test says how for its DUT."""

    #: The block's env (a :class:`~.dv_base_env.BlockEnv`), built as ``self.env``.
    env_type: ClassVar[type]

    @classmethod
    async def prepare(cls, dut: Any, ctx: dict[str, Any]) -> None:
        """Start the clock, reset ``dut`` and open ``ctx["transports"]`` into it."""
        raise NotImplementedError

    def configure(self, ctx: dict[str, Any]) -> dict[str, object]:
        """The test's own settings from ``ctx`` (as attributes, before the env is built);
        returns what to publish in ConfigDB besides the transports, seed and faults."""
        return {}

    def build_phase(self) -> None:
        ctx = CONTEXT
        self.tp: Any = ctx["transports"]
        self.seed = int(ctx.get("seed", 1))
        db = ConfigDB()
        db.set(None, "*", "transports", self.tp)
        db.set(None, "*", "seed", self.seed)
        for key, value in self.configure(ctx).items():
            db.set(None, "*", key, value)
        for key in FAULT_KEYS:
            if ctx.get(key) is not None:
                db.set(None, "*", key, ctx[key])
        self.env = self.env_type("env", self)

    def expect(self, cycles: int, what: str) -> None:
        """The watchdog's bound: ``what`` of this test completes within ``cycles`` from now."""
        watchdog.expect(cycles, f"{type(self).__name__} {what}")

    def expect_drain(self, cycles: int) -> None:
        """The watchdog's bound of the drain to idle."""
        watchdog.expect(cycles, f"{type(self).__name__}: drain")

    async def start(self) -> None:
        """What comes before the stimulus (registers, stall and gap settings)."""

    async def stream(self) -> None:
        """The stimulus (the tests override it)."""
        raise NotImplementedError

    async def wait_idle(self) -> None:
        """Until the DUT is idle and delivered what the model predicts (or a missing item
        never will), under a bound of its own."""
        raise NotImplementedError

    async def drain(self) -> None:
        """After the stimulus: :meth:`wait_idle`."""
        await self.wait_idle()

    async def finish(self) -> None:
        """The last reads: a few clocks for the monitors to publish the last items."""
        await self.settle()

    async def settle(self, edges: int = 4) -> None:
        """``edges`` falling edges (the monitors publish what the collectors queued)."""
        for _ in range(edges):
            await FallingEdge(self.tp.dut.clk_i)

    async def run_phase(self) -> None:
        self.raise_objection()
        await self.start()
        await self.stream()
        await self.drain()
        await self.finish()
        self.drop_objection()
