// Register with optional triple modular redundancy (dut/SPEC.md REQ-HARD-1).
//
// Tmr = 0: one plain flop with asynchronous active-low reset to ResetValue;
// q_o follows d_i one clock later, mismatch_o is 0.
//
// Tmr = 1: three copies of the flop, all loading d_i, and a bitwise 2-of-3
// majority voter on q_o.  The caller computes d_i from the voted q_o (that
// is what a "_d = _q" default does), so the vote is fed back: a copy struck
// by an upset is outvoted at once and loads the voted value again on the
// next clock, even when the register holds.  mismatch_o is high in every
// cycle in which any bit of the three copies disagrees (combinational from
// the copies, for the TMR_MISMATCH counter).
//
// The copies are one always_ff each.  Identical flops with identical inputs
// are merged by synthesis (Yosys opt_merge, Vivado and Impulse register
// merging), so each copy's process carries (* keep *), which Yosys (read_slang)
// puts on the $dff cell and opt_merge/opt_clean then leave alone; the copy
// variables also carry keep / dont_touch for Vivado and Impulse, which read
// them from the net.  Checked with the pinned Yosys: 3x the flops at Tmr = 1.
module prim_tmr_reg #(
  parameter int unsigned      Width      = 1,
  parameter logic [Width-1:0] ResetValue = '0,
  parameter bit               Tmr        = 1'b0
) (
  input  logic             clk_i,
  input  logic             rst_ni,
  input  logic [Width-1:0] d_i,
  output logic [Width-1:0] q_o,
  output logic             mismatch_o
);

  if (Tmr) begin : g_tmr
    (* keep = "true", dont_touch = "true" *) logic [Width-1:0] q0_q;
    (* keep = "true", dont_touch = "true" *) logic [Width-1:0] q1_q;
    (* keep = "true", dont_touch = "true" *) logic [Width-1:0] q2_q;

    (* keep *) always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        q0_q <= ResetValue;
      end else begin
        q0_q <= d_i;
      end
    end

    (* keep *) always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        q1_q <= ResetValue;
      end else begin
        q1_q <= d_i;
      end
    end

    (* keep *) always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        q2_q <= ResetValue;
      end else begin
        q2_q <= d_i;
      end
    end

    assign q_o        = (q0_q & q1_q) | (q0_q & q2_q) | (q1_q & q2_q);
    assign mismatch_o = |((q0_q ^ q1_q) | (q0_q ^ q2_q));
  end else begin : g_plain
    logic [Width-1:0] q_q;

    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        q_q <= ResetValue;
      end else begin
        q_q <= d_i;
      end
    end

    assign q_o        = q_q;
    assign mismatch_o = 1'b0;
  end

  if (Width < 1) begin : g_bad_width
    $fatal(1, "prim_tmr_reg: Width %0d, at least 1", Width);
  end

endmodule
