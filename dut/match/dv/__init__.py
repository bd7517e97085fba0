"""match dv (siftqual.dut)."""
