"""match (siftqual.dut)."""
