// Synchronous FIFO, first-word fall-through, storage in match_bank_ram.
//
// The RAM's registered read port is the output register: whenever the head
// is empty or being popped and the RAM holds a word, the next word is read,
// so rdata_o/valid_o show the oldest entry without a read request.  A word
// pushed into an empty FIFO appears at the output two cycles later (one
// cycle to land in the RAM, one to read it); count_o counts it from the
// cycle after the push, so a consumer may size its work on count_o before
// valid_o rises.  The RAM never reads the address written in the same cycle
// (a word becomes readable the cycle after its write), so its read-first
// behaviour does not matter.
//
// A push while full and a pop while empty are ignored.
//
// Hardened variant (dut/SPEC.md REQ-HARD-1, -3..6): Tmr = 1 triplicates the
// pointers, the count and the output valid bit; Ecc = 1 stores each word as
// Width / 64 Hsiao (72, 64) codewords with correction, write-back and a
// scrubber in the read port's idle cycles (match_ecc_ram, Hold = 1 keeps
// the output word while no word is loaded).  Same cycle behaviour.
module match_fifo #(
  parameter int unsigned Width = 32,
  parameter int unsigned Depth = 16,
  parameter bit          Tmr   = 1'b0,
  parameter bit          Ecc   = 1'b0,
  localparam int unsigned CntW = $clog2(Depth + 1),
  localparam int unsigned PtrW = (Depth > 1) ? $clog2(Depth) : 1
) (
  input  logic             clk_i,
  input  logic             rst_ni,
  input  logic             push_i,
  input  logic [Width-1:0] wdata_i,
  output logic             full_o,
  input  logic             pop_i,
  output logic [Width-1:0] rdata_o,
  output logic             valid_o,
  output logic             empty_o,
  output logic [CntW-1:0]  count_o,
  // Hardened-variant status (0 in the base variant)
  output logic             ecc_corr_o,
  output logic             ecc_uncorr_o,
  output logic             tmr_err_o
);

  logic [PtrW-1:0] wr_ptr_q, rd_ptr_q;
  logic [CntW-1:0] ram_cnt_q;  // words in the RAM, not yet in the output register
  logic            out_valid_q;
  logic push, pop, load;

  assign count_o = ram_cnt_q + CntW'(out_valid_q);
  assign full_o  = (count_o == CntW'(Depth));
  assign push    = push_i & ~full_o;
  assign pop     = pop_i & out_valid_q;
  assign load    = (ram_cnt_q != '0) & (~out_valid_q | pop);

  function automatic logic [PtrW-1:0] ptr_inc(logic [PtrW-1:0] p);
    return (p == PtrW'(Depth - 1)) ? '0 : p + 1'b1;
  endfunction

  logic [PtrW-1:0] wr_ptr_d, rd_ptr_d;
  logic [CntW-1:0] ram_cnt_d;
  logic            out_valid_d;

  always_comb begin
    wr_ptr_d    = push ? ptr_inc(wr_ptr_q) : wr_ptr_q;
    rd_ptr_d    = load ? ptr_inc(rd_ptr_q) : rd_ptr_q;
    ram_cnt_d   = ram_cnt_q + CntW'(push) - CntW'(load);
    out_valid_d = load | (out_valid_q & ~pop);
  end

  // Control state: one register, TMR'd at Tmr = 1 (REQ-HARD-1).
  typedef struct packed {
    logic            out_valid;
    logic [CntW-1:0] ram_cnt;
    logic [PtrW-1:0] rd_ptr;
    logic [PtrW-1:0] wr_ptr;
  } ctrl_t;

  ctrl_t ctrl_d, ctrl_q;
  logic ctrl_mm;

  assign ctrl_d.out_valid = out_valid_d;
  assign ctrl_d.ram_cnt   = ram_cnt_d;
  assign ctrl_d.rd_ptr    = rd_ptr_d;
  assign ctrl_d.wr_ptr    = wr_ptr_d;

  prim_tmr_reg #(
    .Width($bits(ctrl_t)),
    .Tmr  (Tmr)
  ) u_ctrl_reg (
    .clk_i,
    .rst_ni,
    .d_i       (ctrl_d),
    .q_o       (ctrl_q),
    .mismatch_o(ctrl_mm)
  );

  assign out_valid_q = ctrl_q.out_valid;
  assign ram_cnt_q   = ctrl_q.ram_cnt;
  assign rd_ptr_q    = ctrl_q.rd_ptr;
  assign wr_ptr_q    = ctrl_q.wr_ptr;

  logic ram_tmr_err, unused_sweep;

  match_ecc_ram #(
    .Width(Width),
    .Depth(Depth),
    .Ecc  (Ecc),
    .Tmr  (Tmr),
    .LaneK(64),
    .LaneR(8),
    .Hold (1'b1)
  ) u_ram (
    .clk_i,
    .rst_ni,
    .we_i     (push),
    .waddr_i  (wr_ptr_q),
    .wdata_i,
    .re_i     (load),
    .raddr_i  (rd_ptr_q),
    .rdata_o,
    .corr_o   (ecc_corr_o),
    .uncorr_o (ecc_uncorr_o),
    .sweep_o  (unused_sweep),
    .tmr_err_o(ram_tmr_err)
  );

  assign tmr_err_o = ctrl_mm | ram_tmr_err;

  assign valid_o = out_valid_q;
  assign empty_o = ~out_valid_q;

  // ---- Checks ---------------------------------------------------------------

  if (Width < 1 || Depth < 2) begin : g_bad_shape
    $fatal(1, "match_fifo: Width %0d, Depth %0d (at least 1 and 2)", Width, Depth);
  end

  // Simulation checks (Verilator --assert).  Not in synthesis, and not in the
  // fault-injection build (SIFTQUAL_FI): an upset may break them, and there
  // only the bound FSM checkers decide a crash (REQ-FI-4).
  // verilog_format: off  (the formatter splits labelled concurrent assertions)
`ifndef SYNTHESIS
`ifndef SIFTQUAL_FI
  // Checked from the first clock after reset: sampling the asynchronous
  // rst_ni itself would make it a synchronous net too (SYNCASYNCNET).
  logic chk_on_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      chk_on_q <= 1'b0;
    end else begin
      chk_on_q <= 1'b1;
    end
  end

  // Never more words than the depth (no overflow), the RAM never read
  // empty (no underflow), and the pointers ram_cnt_q apart.
  Count_A: assert property (@(posedge clk_i) disable iff (!chk_on_q) 32'(count_o) <= Depth)
    else $error("match_fifo: count %0d exceeds the depth", count_o);
  Under_A: assert property (@(posedge clk_i) disable iff (!chk_on_q) load |-> ram_cnt_q != '0)
    else $error("match_fifo: read of an empty RAM");
  Ptr_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      32'(wr_ptr_q) < Depth && 32'(rd_ptr_q) < Depth &&
      (32'(rd_ptr_q) + 32'(ram_cnt_q)) % Depth == 32'(wr_ptr_q))
    else $error("match_fifo: pointers %0d, %0d and count %0d disagree", wr_ptr_q, rd_ptr_q,
                ram_cnt_q);
`endif
`endif
// verilog_format: on

endmodule
