// Simple dual-port RAM: one write port, one registered read port, one clock.
//
// Written in the template both Vivado (7-series) and NanoXplore Impulse map to
// block RAM: a plain unpacked array, write and registered read in one
// always_ff, no reset on the array or on the read register (a reset would
// force the output register into fabric).  A read of the address written in
// the same cycle returns the old word (read-first); no user of this RAM
// relies on write-through.  rdata_o holds its value while re_i is low, which
// lets match_fifo use the read register as its first-word-fall-through output.
module match_bank_ram #(
  parameter int unsigned Width = 32,
  parameter int unsigned Depth = 1024,
  localparam int unsigned AddrW = (Depth > 1) ? $clog2(Depth) : 1
) (
  input  logic             clk_i,
  input  logic             we_i,
  input  logic [AddrW-1:0] waddr_i,
  input  logic [Width-1:0] wdata_i,
  input  logic             re_i,
  input  logic [AddrW-1:0] raddr_i,
  output logic [Width-1:0] rdata_o
);

  logic [Width-1:0] mem[Depth];

  always_ff @(posedge clk_i) begin
    if (we_i) begin
      mem[waddr_i] <= wdata_i;
    end
    if (re_i) begin
      rdata_o <= mem[raddr_i];
    end
  end

  if (Width < 1 || Depth < 1) begin : g_bad_shape
    $fatal(1, "match_bank_ram: Width %0d, Depth %0d (at least 1)", Width, Depth);
  end

endmodule
