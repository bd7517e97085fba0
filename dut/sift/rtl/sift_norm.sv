// Normalisation and quantisation of one descriptor (REQ-DESC-4), and the
// engine's result register.
//
// start_i takes h (the accumulators of sift_desc) and S = sum h, clipped on
// the way in: h'_j = min(h_j, S >> 7) into the normaliser's own 136
// registers, so the accumulators are free for the next pass at once.  Then,
// always the same clocks whatever the data:
//  * S' = sum h', NDiv bins a clock: the register ring rotates by NDiv, so
//    the bins summed (and later divided) are always positions 0..NDiv-1;
//  * 136 / NDiv rounds of NDiv sift_div in parallel, (h'_j << 16) / S' with
//    13 quotient bits: the divider's saturation is min(8191, ...) of the
//    SPEC.  S' = 0 means every h' is 0: dividing by 1 gives the 0s of the
//    SPEC.  The quotients shift into the result register NDiv at a time.
// The result is then held on res_*_o until res_ready_i.  ready_o: a start is
// taken (idle, no result held).
module sift_norm
  import sift_pkg::DescQW;
#(
  parameter int unsigned AccW = 41,
  parameter int unsigned NDiv = 8,   // divides 136
  parameter int unsigned MetaW = 18  // opaque: travels with the result
) (
  input  logic                      clk_i,
  input  logic                      rst_ni,
  output logic                      ready_o,
  input  logic                      start_i,
  input  logic [135:0][AccW-1:0]    h_i,
  input  logic [AccW-1:0]           s_i,
  input  logic [MetaW-1:0]          meta_i,
  output logic                      res_valid_o,
  input  logic                      res_ready_i,
  output logic [MetaW-1:0]          res_meta_o,
  output logic [135:0][12:0]        res_desc_o
);

  localparam int unsigned NumW = AccW + 16;
  localparam int unsigned Rounds = 136 / NDiv;
  localparam int unsigned CW = $clog2(Rounds + 1);

  typedef enum logic [2:0] {
    Idle,
    Sum,
    DivStart,
    DivWait,
    Out
  } state_e;
  state_e state_q;
  logic [CW-1:0]   cnt_q;
  logic [AccW-1:0] hq_q [136];
  logic [AccW-1:0] sp_q;
  logic [12:0]     q_q  [136];
  logic [MetaW-1:0] meta_q;

  logic [AccW-1:0] clip;
  assign clip = s_i >> 7;

  // NDiv bins of the ring at once.
  logic [AccW-1:0] part;
  always_comb begin
    part = '0;
    for (int k = 0; k < int'(NDiv); k++) part = part + hq_q[k];
  end

  // The dividers: the first round starts from DivStart with bins 0..NDiv-1,
  // each later one in the clock the previous round is done, with the next
  // NDiv bins (the ring rotates at the end of that clock).
  logic [NDiv-1:0] done;
  logic [NDiv-1:0] busy;
  logic [12:0]     quot [NDiv];
  logic            div_start;
  logic [AccW-1:0] den;
  assign den = (sp_q == '0) ? AccW'(1) : sp_q;
  assign div_start = (state_q == DivStart) || (state_q == DivWait && done[0] && cnt_q != '0);

  for (genvar k = 0; k < NDiv; k++) begin : g_div
    logic [NumW-1:0] num;
    assign num = NumW'(state_q == DivWait ? hq_q[(NDiv+k)%136] : hq_q[k]) << 16;
    sift_div #(
      .NumW(NumW),
      .DenW(AccW),
      .QW(DescQW)
    ) u_div (
      .clk_i,
      .rst_ni,
      .start_i(div_start),
      .num_i(num),
      .den_i(den),
      .busy_o(busy[k]),
      .done_o(done[k]),
      .quot_o(quot[k])
    );
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      state_q <= Idle;
      cnt_q   <= '0;
      sp_q    <= '0;
      meta_q  <= '0;
      for (int j = 0; j < 136; j++) begin
        hq_q[j] <= '0;
        q_q[j]  <= '0;
      end
    end else begin
      unique case (state_q)
        Idle: begin
          if (start_i) begin
            for (int j = 0; j < 136; j++) hq_q[j] <= (h_i[j] < clip) ? h_i[j] : clip;
            sp_q    <= '0;
            meta_q  <= meta_i;
            cnt_q   <= CW'(Rounds);
            state_q <= Sum;
          end
        end
        Sum: begin
          sp_q <= sp_q + part;
          for (int j = 0; j < 136; j++) hq_q[j] <= hq_q[(j+NDiv)%136];
          cnt_q <= cnt_q - 1'b1;
          if (cnt_q == CW'(1)) begin
            cnt_q   <= CW'(Rounds);
            state_q <= DivStart;
          end
        end
        DivStart: begin
          cnt_q   <= cnt_q - 1'b1;
          state_q <= DivWait;
        end
        DivWait: begin
          if (done[0]) begin
            for (int j = 0; j < 136; j++) hq_q[j] <= hq_q[(j+NDiv)%136];
            for (int j = 0; j < 136 - int'(NDiv); j++) q_q[j] <= q_q[j+NDiv];
            for (int k = 0; k < int'(NDiv); k++) q_q[136-NDiv+k] <= quot[k];
            if (cnt_q == '0) begin
              state_q <= Out;
            end else begin
              cnt_q <= cnt_q - 1'b1;
            end
          end
        end
        default: begin  // Out
          if (res_ready_i) state_q <= Idle;
        end
      endcase
    end
  end

  assign ready_o     = state_q == Idle;
  assign res_valid_o = state_q == Out;
  assign res_meta_o  = meta_q;
  for (genvar j = 0; j < 136; j++) begin : g_res
    assign res_desc_o[j] = q_q[j];
  end

  logic unused;
  assign unused = ^{busy, done[NDiv-1:1]};

  initial begin
    if (136 % NDiv != 0) $fatal(1, "sift_norm: NDiv must divide 136");
  end

endmodule
