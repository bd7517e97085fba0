"""prim dv (siftqual.dut)."""
