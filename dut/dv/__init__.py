"""The DV library every block's cocotb tests use (clock, streams, watchdog, registers)."""
