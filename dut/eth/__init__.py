"""eth (siftqual.dut)."""
