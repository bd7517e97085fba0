// The merger of the keypoint core: the four octaves' result FIFOs into one
// keypoint stream (dut/SPEC.md REQ-KP-6, REQ-KPS-1, REQ-KPS-4).
//
// A frame is SOF, its records in (E, k) order, EOF.  A record leaves when
// no octave can still produce a smaller key: every other octave's head is
// a larger key or its frame's END, or, when its FIFO is empty, its lower
// bound lb_i is larger (at an equal key the lower octave goes first).  The
// EOF leaves when every octave's head is its frame's END; it carries the
// front end's final flags with KP_OVERFLOW added when an octave dropped
// keypoints under the credit rule.
//
// flush_i (the pyramid abandoned a frame; the octaves are reset with it)
// ends the frame being sent with an EOF flagged KP_OVERFLOW (its records
// are cut), forgets the frames waiting, and keeps the newest frame's
// metadata: that frame, the one that began with the early start, is the
// next to be sent.
module sift_merge #(
  parameter int unsigned H = 1088,
  parameter int unsigned ResW = 2 + sift_core_pkg::KeyW + 12 + 1800,
  localparam int unsigned KeyW = sift_core_pkg::KeyW
) (
  input  logic                      clk_i,
  input  logic                      rst_ni,
  input  logic [3:0]                res_valid_i,
  input  logic [3:0][ResW-1:0]      res_data_i,
  output logic [3:0]                res_pop_o,
  input  logic [3:0][KeyW-1:0]      lb_i,
  input  logic                      flush_i,
  // frame metadata: at the frame's start and its end
  input  logic                      sof_i,
  input  logic [15:0]               sof_frame_count_i,
  input  logic [15:0]               sof_block_id_i,
  input  logic                      eof_i,
  input  logic [15:0]               eof_flags_i,
  // the keypoint stream
  output logic                      kp_valid_o,
  input  logic                      kp_ready_i,
  output logic [1:0]                kp_kind_o,
  output logic [1799:0]             kp_data_o,
  output logic [11:0]               kp_score_o,
  output logic [15:0]               frames_o
);

  import sift_core_pkg::*;

  // ---- metadata FIFOs (a frame's SOF and flags wait here for its turn) ----
  logic meta_valid, flags_valid, meta_pop, flags_pop;
  logic [31:0] meta;
  logic [15:0] flags;
  logic [2:0] unused_cnt_a, unused_cnt_b;
  logic unused_full_a, unused_full_b;
  // The metadata FIFOs are cleared with the octaves; the newest frame's
  // metadata go back in the cycle after.
  logic fifo_rst_n, repush_q, cut_q;
  logic [31:0] last_meta_q;
  assign fifo_rst_n = rst_ni && !flush_i;
  sift_fifo #(
    .Width(32),
    .Depth(4)
  ) u_meta (
    .clk_i,
    .rst_ni (fifo_rst_n),
    .push_i (sof_i || repush_q),
    .wdata_i(sof_i ? {sof_frame_count_i, sof_block_id_i} : last_meta_q),
    .full_o (unused_full_a),
    .pop_i  (meta_pop),
    .rdata_o(meta),
    .valid_o(meta_valid),
    .count_o(unused_cnt_a)
  );
  sift_fifo #(
    .Width(16),
    .Depth(4)
  ) u_flags (
    .clk_i,
    .rst_ni (fifo_rst_n),
    .push_i (eof_i),
    .wdata_i(eof_flags_i),
    .full_o (unused_full_b),
    .pop_i  (flags_pop),
    .rdata_o(flags),
    .valid_o(flags_valid),
    .count_o(unused_cnt_b)
  );

  // ---- the heads ----
  logic [3:0] fin, dropped, is_kp;
  logic [3:0][KeyW-1:0] key;
  for (genvar k = 0; k < 4; k++) begin : g_head
    assign fin[k]     = res_valid_i[k] && res_data_i[k][ResW-1];
    assign dropped[k] = res_data_i[k][ResW-2];
    assign is_kp[k]   = res_valid_i[k] && !res_data_i[k][ResW-1];
    assign key[k]     = res_data_i[k][ResW-3 -: KeyW];
  end

  // The smallest (key, octave) among the records at the heads.
  logic       any_kp;
  logic [1:0] best;
  always_comb begin
    any_kp = 1'b0;
    best   = '0;
    for (int k = 3; k >= 0; k--) begin
      if (is_kp[k] && (!any_kp || key[k] <= key[best])) begin
        any_kp = 1'b1;
        best   = 2'(k);
      end
    end
  end
  // No octave without a head may still produce a smaller key.
  logic safe;
  always_comb begin
    safe = any_kp;
    for (int j = 0; j < 4; j++) begin
      if (!res_valid_i[j] && 2'(j) != best) begin
        if (!(key[best] < lb_i[j] || (key[best] == lb_i[j] && best < 2'(j)))) safe = 1'b0;
      end
    end
  end

  logic all_fin, any_dropped;
  assign all_fin     = &fin;
  assign any_dropped = |(fin & dropped);

  // ---- the output register ----
  logic        sof_sent_q;
  logic        out_valid_q;
  logic [1:0]  out_kind_q;
  logic [1799:0] out_data_q;
  logic [11:0] out_score_q;
  logic        load;
  assign load = !out_valid_q || kp_ready_i;

  logic send_sof, send_eof, send_kp, send_cut;
  assign send_cut = load && cut_q;
  assign send_sof = load && !cut_q && !sof_sent_q && meta_valid && !flush_i;
  assign send_eof = load && !cut_q && sof_sent_q && all_fin && flags_valid && !flush_i;
  assign send_kp  = load && !cut_q && sof_sent_q && !all_fin && safe && !flush_i;

  assign meta_pop  = send_sof;
  assign flags_pop = send_eof;
  always_comb begin
    res_pop_o = '0;
    if (send_eof) res_pop_o = 4'hF;
    if (send_kp) res_pop_o[best] = 1'b1;
  end

  logic [15:0] eof_flags, overflow;
  assign overflow  = 16'(1) << KpOverflowBit;
  assign eof_flags = send_cut ? overflow : (flags | (any_dropped ? overflow : 16'h0));

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      sof_sent_q  <= 1'b0;
      out_valid_q <= 1'b0;
      out_kind_q  <= KindKp;
      out_data_q  <= '0;
      out_score_q <= '0;
      frames_o    <= '0;
      repush_q    <= 1'b0;
      cut_q       <= 1'b0;
      last_meta_q <= '0;
    end else begin
      repush_q <= flush_i;
      if (sof_i) last_meta_q <= {sof_frame_count_i, sof_block_id_i};
      if (flush_i && sof_sent_q) cut_q <= 1'b1;
      if (kp_ready_i) out_valid_q <= 1'b0;
      if (send_cut) begin
        cut_q       <= 1'b0;
        sof_sent_q  <= 1'b0;
        out_valid_q <= 1'b1;
        out_kind_q  <= KindEof;
        out_data_q  <= 1800'(eof_flags);
        out_score_q <= '0;
        frames_o    <= frames_o + 1'b1;
      end else if (send_sof) begin
        sof_sent_q  <= 1'b1;
        out_valid_q <= 1'b1;
        out_kind_q  <= KindSof;
        out_data_q  <= 1800'({12'(H), meta[31:16], meta[15:0], 16'h0});
        out_score_q <= '0;
      end else if (send_eof) begin
        sof_sent_q  <= 1'b0;
        out_valid_q <= 1'b1;
        out_kind_q  <= KindEof;
        out_data_q  <= 1800'(eof_flags);
        out_score_q <= '0;
        frames_o    <= frames_o + 1'b1;
      end else if (send_kp) begin
        out_valid_q <= 1'b1;
        out_kind_q  <= KindKp;
        out_data_q  <= res_data_i[best][1799:0];
        out_score_q <= res_data_i[best][1811:1800];
      end
    end
  end

  assign kp_valid_o = out_valid_q;
  assign kp_kind_o  = out_kind_q;
  assign kp_data_o  = out_data_q;
  assign kp_score_o = out_score_q;

  logic unused;
  assign unused = ^{unused_cnt_a, unused_cnt_b, unused_full_a, unused_full_b};

endmodule
