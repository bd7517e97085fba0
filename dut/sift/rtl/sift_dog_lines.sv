// The line buffers of one DoG layer for the detector: NSlots rows of Depth
// values, one block RAM each, a row per slot in a ring (dut/sift/dv/
// detect_README.md, "Memory").
//
// Every slot is a simple dual-port RAM in the template Vivado and NanoXplore
// Impulse map to block RAM: a plain array, write and registered read in one
// always_ff, no reset on the array nor on the read register.  All slots share
// the read address (the detector reads one column of every stored row at
// once) and one slot is written at a time.  The detector never reads a slot
// in the cycle it writes the same slot (the ring is long enough), so the
// collision behaviour of the target RAM does not matter.
module sift_dog_lines #(
  parameter int unsigned Width = 13,
  parameter int unsigned Depth = 2048,
  parameter int unsigned NSlots = 3,
  localparam int unsigned AddrW = (Depth > 1) ? $clog2(Depth) : 1,
  localparam int unsigned SlotW = (NSlots > 1) ? $clog2(NSlots) : 1
) (
  input  logic                         clk_i,
  input  logic                         we_i,
  input  logic [SlotW-1:0]             wslot_i,
  input  logic [AddrW-1:0]             waddr_i,
  input  logic [Width-1:0]             wdata_i,
  input  logic                         re_i,
  input  logic [AddrW-1:0]             raddr_i,
  output logic [NSlots-1:0][Width-1:0] rdata_o
);

  for (genvar s = 0; s < NSlots; s++) begin : g_slot
    // no_rw_check: Yosys may leave a same-address read and write undefined,
    // so it adds no read-first bypass on RAMs without that mode (NX_RAM).
    (* no_rw_check *)
    logic [Width-1:0] mem[Depth];

    always_ff @(posedge clk_i) begin
      if (we_i && wslot_i == SlotW'(s)) begin
        mem[waddr_i] <= wdata_i;
      end
      if (re_i) begin
        rdata_o[s] <= mem[raddr_i];
      end
    end
  end

  if (Width < 1 || Depth < 2 || NSlots < 2) begin : g_bad_shape
    $fatal(1, "sift_dog_lines: Width %0d, Depth %0d, NSlots %0d", Width, Depth, NSlots);
  end

endmodule
