"""BlockEnv: the env skeleton of every block (OpenTitan's ``dv_base_env``, in pyuvm).

A block's env is a table, not code: the components it builds (agents,
monitors, the predictor, the scoreboards, coverage), the ConfigDB settings
they need before they are built, and the analysis connections between them.

```
sequences -> agent: driver --> transports --> DUT --> transports --> monitors
                     | ap (every item performed)                        | ap
                     v                                                  v
                predictor --------------- ap ----------------------> scoreboard(s)
```

* :attr:`BlockEnv.components`: ``(name, class)``, built in that order as
  attributes of the env (``self.predictor``, ``self.scoreboard``, ...);
* :attr:`BlockEnv.settings`: ``(path, key, value)`` set in ConfigDB below the
  env before anything is built (the eth agent's ``eth_mode``);
* :attr:`BlockEnv.connections`: ``("grey.driver.ap", "predictor.analysis_export")``,
  ports and exports by attribute path, connected in connect_phase;
* a ``scoreboard`` is given the ``predictor`` (the epochs and counts it
  keeps), and the env checks that its scoreboards together compare every
  stream the block description names (``dut/<block>/block.yaml``
  ``scoreboard``): a stream added to the description without a scoreboard
  for it fails at elaboration, not silently.

ConfigDB above the env (set by the test, :class:`~.dv_base_test.BlockTest`):
``transports``, ``seed`` and the block's own keys, ``fault``/``fault_frame``
for the environment's own bug-catching tests.
"""

from __future__ import annotations

from typing import Any, ClassVar

from pyuvm import ConfigDB, uvm_env

from siftqual.ground import blocks

from .dv_base_scoreboard import BlockScoreboard


class BlockEnv(uvm_env):
    """Builds :attr:`components`, sets :attr:`settings`, wires :attr:`connections`."""

    #: The block description's name (``dut/<block>/block.yaml``).
    block: ClassVar[str] = ""
    components: ClassVar[tuple[tuple[str, type], ...]] = ()
    settings: ClassVar[tuple[tuple[str, str, object], ...]] = ()
    connections: ClassVar[tuple[tuple[str, str], ...]] = ()

    def build_phase(self) -> None:
        db = ConfigDB()
        for path, key, value in self.settings:
            db.set(self, path, key, value)
        for name, cls in self.components:
            setattr(self, name, cls(name, self))

    def connect_phase(self) -> None:
        for port, export in self.connections:
            self.at(port).connect(self.at(export))
        scoreboard, predictor = getattr(self, "scoreboard", None), getattr(self, "predictor", None)
        if scoreboard is not None and predictor is not None:
            scoreboard.predictor = predictor
        self._check_streams()

    def at(self, path: str) -> Any:
        """The component, port or export at ``path`` (attribute names below the env)."""
        obj: Any = self
        for part in path.split("."):
            obj = getattr(obj, part)
        return obj

    def _check_streams(self) -> None:
        """Every stream of the block description compared by one of the scoreboards."""
        if not self.block:
            return
        named = blocks.block(self.block).scoreboard
        compared = {
            s
            for name, _ in self.components
            if isinstance(sb := getattr(self, name), BlockScoreboard)
            for s in sb.streams
        }
        missing = [s for s in named if s not in compared]
        if missing:
            raise ValueError(
                f"{type(self).__name__}: no scoreboard compares the streams {missing} that "
                f"dut/{self.block}/block.yaml names"
            )
