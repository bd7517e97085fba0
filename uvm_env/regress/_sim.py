"""Child process of one regression job: one cocotb testcase (or a batch) at one seed.

Run as ``python -m siftqual.uvm_env.regress._sim SPEC_JSON`` by
:func:`siftqual.uvm_env.regress.jobs.run_job`; stdout and stderr are the
job's log.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

from siftqual.ground.cocotb_build import PARAMS_ENV


def main(argv: list[str]) -> int:
    """Run the spec's testcase on its build; the cocotb results file is the outcome."""
    from cocotb_tools.runner import get_runner

    from siftqual.ground.lifeline import bind_to_parent

    # The job runs in a session of its own (for its timeout's killpg); tie
    # it to the regression so that killing the regression ends it too.
    bind_to_parent()
    spec = json.loads(argv[0])
    testcases = spec.get("testcases") or [spec["testcase"]]
    # The cocotb side imports the module (and its helpers) from test_dir; the
    # runner hands sys.path to the simulator as PYTHONPATH.
    sys.path.insert(0, spec["test_dir"])
    runner = get_runner("verilator")
    runner.test(
        hdl_toplevel=spec["toplevel"],
        hdl_toplevel_lang="verilog",
        test_module=spec["module"],
        build_dir=spec["build_dir"],
        # Run in the job's own folder: waves, results and cocotb's scratch
        # files of parallel jobs never collide, and the source tree stays clean.
        test_dir=spec["work_dir"],
        # Exact names: the runner's own testcase filter also matches suffixes.
        test_filter=rf"\.({'|'.join(map(re.escape, testcases))})$",
        seed=spec["seed"],
        waves=bool(spec.get("waves")),
        extra_env={PARAMS_ENV: json.dumps(spec["params"])},
        results_xml=str(Path(spec["work_dir"]) / "results.xml"),
    )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
