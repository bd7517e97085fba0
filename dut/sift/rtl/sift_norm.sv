// Normalisation and quantisation of one descriptor (REQ-DESC-4), and the
// engine's result register.
//
// start_i takes S = sum h and the clip S >> 7; the bins h stay in
// sift_desc's buffer, read two entries of its four banks (8 bins) a clock,
// and clipped as they are read, h'_j = min(h_j, S >> 7), so the accumulator
// is free for the next pass at once.  Then, always the same clocks whatever
// the data:
//  * S' = sum h', 8 bins a clock (entries 2c and 2c + 1 in clock c);
//  * 17 rounds of 8 sift_div in parallel, (h'_j << 16) / S' with 13 quotient
//    bits, round r on entries 2r and 2r + 1: the divider's saturation is
//    min(8191, ...) of the SPEC.  S' = 0 means every h' is 0: dividing by 1
//    gives the 0s of the SPEC.  The quotients shift into the result register
//    8 at a time, and a fixed permutation puts each at its bin.
// The result is then held on res_*_o until res_ready_i.  ready_o: a start is
// taken (idle, no result held).
module sift_norm
  import sift_pkg::DescQW;
  import sift_pkg::NDiv;
#(
  parameter int unsigned AccW = 41,
  parameter int unsigned MetaW = 18  // opaque: travels with the result
) (
  input  logic                      clk_i,
  input  logic                      rst_ni,
  output logic                      ready_o,
  input  logic                      start_i,
  input  logic [AccW-1:0]           s_i,
  // sift_desc's last finished buffer: entries rd_ent_o[n] of its four banks.
  output logic [1:0][5:0]           rd_ent_o,
  input  logic [1:0][3:0][AccW-1:0] rd_h_i,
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
  logic [CW-1:0]   cnt_q;   // clocks or rounds left
  logic [CW-1:0]   pos_q;   // the entry pair read: 2 pos, 2 pos + 1
  logic [AccW-1:0] clip_q;
  logic [AccW-1:0] sp_q;
  logic [12:0]     q_q  [136];
  logic [MetaW-1:0] meta_q;

  assign rd_ent_o[0] = 6'({pos_q, 1'b0});
  assign rd_ent_o[1] = 6'({pos_q, 1'b1});

  // The 8 bins read, clipped: slot k is bank k mod 4 of entry 2 pos + k / 4.
  logic [AccW-1:0] hc [NDiv];
  logic [AccW-1:0] part;
  always_comb begin
    part = '0;
    for (int k = 0; k < int'(NDiv); k++) begin
      hc[k] = (rd_h_i[k/4][k%4] < clip_q) ? rd_h_i[k/4][k%4] : clip_q;
      part  = part + hc[k];
    end
  end

  // The dividers: the first round starts from DivStart, each later one in
  // the clock the previous round is done, with the next entry pair.
  logic [NDiv-1:0] done;
  logic [NDiv-1:0] busy;
  logic [12:0]     quot [NDiv];
  logic            div_start;
  logic [AccW-1:0] den;
  assign den = (sp_q == '0) ? AccW'(1) : sp_q;
  assign div_start = (state_q == DivStart) || (state_q == DivWait && done[0] && cnt_q != '0);

  for (genvar k = 0; k < NDiv; k++) begin : g_div
    sift_div #(
      .NumW(NumW),
      .DenW(AccW),
      .QW(DescQW)
    ) u_div (
      .clk_i,
      .rst_ni,
      .start_i(div_start),
      .num_i(NumW'(hc[k]) << 16),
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
      pos_q   <= '0;
      clip_q  <= '0;
      sp_q    <= '0;
      meta_q  <= '0;
      for (int j = 0; j < 136; j++) q_q[j] <= '0;
    end else begin
      unique case (state_q)
        Idle: begin
          if (start_i) begin
            clip_q  <= s_i >> 7;
            sp_q    <= '0;
            meta_q  <= meta_i;
            pos_q   <= '0;
            cnt_q   <= CW'(Rounds);
            state_q <= Sum;
          end
        end
        Sum: begin
          sp_q  <= sp_q + part;
          pos_q <= pos_q + 1'b1;
          cnt_q <= cnt_q - 1'b1;
          if (cnt_q == CW'(1)) begin
            pos_q   <= '0;
            cnt_q   <= CW'(Rounds);
            state_q <= DivStart;
          end
        end
        DivStart: begin
          cnt_q   <= cnt_q - 1'b1;
          pos_q   <= pos_q + 1'b1;
          state_q <= DivWait;
        end
        DivWait: begin
          if (done[0]) begin
            for (int j = 0; j < 136 - int'(NDiv); j++) q_q[j] <= q_q[j+NDiv];
            for (int k = 0; k < int'(NDiv); k++) q_q[136-NDiv+k] <= quot[k];
            if (cnt_q == '0) begin
              state_q <= Out;
            end else begin
              cnt_q <= cnt_q - 1'b1;
              pos_q <= pos_q + 1'b1;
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

  // q_q[8 r + k] is bank k mod 4 of entry e = 2 r + k / 4 (sift_desc's map):
  // e < 32 holds ring bin (sb, o) = (2 (e >> 2) + 2 - bank[1], 2 (e & 3) +
  // bank[0]); e = 32, 33 the centre's (0, 4 (e - 32) + bank).
  for (genvar r = 0; r < Rounds; r++) begin : g_res
    for (genvar k = 0; k < NDiv; k++) begin : g_slot
      localparam int unsigned E = 2 * r + k / 4;
      localparam int unsigned B = k % 4;
      localparam int unsigned Bin = (E < 32)
          ? 8 * (2 * (E / 4) + 2 - B / 2) + 2 * (E % 4) + B % 2
          : 4 * (E - 32) + B;
      assign res_desc_o[Bin] = q_q[NDiv*r+k];
    end
  end

  logic unused;
  assign unused = ^{busy, done[NDiv-1:1]};

  initial begin
    if (NDiv != 8) $fatal(1, "sift_norm: a round is two entries of sift_desc's four banks");
  end

endmodule
