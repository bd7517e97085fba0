// Unsigned restoring divider, one quotient bit per clock, for the sparse
// divisions of the detector (REQ-KP-5), the orientation offset (REQ-ORI-4)
// and the descriptor's normalisation (REQ-DESC-4).
//
// quot_o = min(floor(num_i / den_i), 2^QW - 1).  A division takes QW clocks
// whatever its operands (the schedulers budget with a fixed figure): start_i
// in cycle 0, done_o in cycle QW, quot_o held until the next start.  The
// saturation is decided at the start (num >= den * 2^QW); the iterations
// still run so that the timing does not depend on the data.
module sift_div #(
  parameter int unsigned NumW = 32,
  parameter int unsigned DenW = 32,
  parameter int unsigned QW   = 16,
  localparam int unsigned RemW = (NumW > DenW + QW) ? NumW : DenW + QW,
  localparam int unsigned CntW = $clog2(QW + 1)
) (
  input  logic            clk_i,
  input  logic            rst_ni,
  input  logic            start_i,   // takes num_i, den_i; ignored while busy_o
  input  logic [NumW-1:0] num_i,
  input  logic [DenW-1:0] den_i,     // non-zero
  output logic            busy_o,
  output logic            done_o,    // one-cycle pulse
  output logic [QW-1:0]   quot_o
);

  logic [RemW-1:0] rem_q;   // what is left of the numerator
  logic [RemW-1:0] dsh_q;   // the divisor, aligned with the quotient bit cnt_q - 1
  logic [QW-1:0]   quot_q;
  logic [CntW-1:0] cnt_q;
  logic            sat_q;
  logic            done_q;

  // num >= den * 2^QW, without forming the product: floor(num / 2^QW) >= den.
  logic sat_d;
  assign sat_d = RemW'(num_i >> QW) >= RemW'(den_i);

  logic take;
  assign take = rem_q >= dsh_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      rem_q  <= '0;
      dsh_q  <= '0;
      quot_q <= '0;
      cnt_q  <= '0;
      sat_q  <= 1'b0;
      done_q <= 1'b0;
    end else begin
      done_q <= 1'b0;
      if (cnt_q == '0) begin
        if (start_i) begin
          rem_q  <= RemW'(num_i);
          dsh_q  <= RemW'(den_i) << (QW - 1);
          quot_q <= '0;
          cnt_q  <= CntW'(QW);
          sat_q  <= sat_d;
        end
      end else begin
        if (take) rem_q <= rem_q - dsh_q;
        quot_q <= {quot_q[QW-2:0], take};
        dsh_q  <= dsh_q >> 1;
        cnt_q  <= cnt_q - 1'b1;
        done_q <= cnt_q == CntW'(1);
      end
    end
  end

  assign busy_o = cnt_q != '0;
  assign done_o = done_q;
  assign quot_o = sat_q ? '1 : quot_q;

  // The quotient register shifts in one bit a clock: QW >= 2 keeps the
  // concatenation above well formed.
  initial begin
    if (QW < 2) $fatal(1, "sift_div: QW must be at least 2");
  end

endmodule
