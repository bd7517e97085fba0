"""eth dv (siftqual.dut)."""
