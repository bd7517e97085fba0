"""prim (siftqual.dut)."""
