// The reorder store of one octave of the keypoint core (dut/sift/README.md,
// "The keypoint core"): engine results arrive in any order and leave in
// sequence order, so that no engine ever waits for another's result.
//
// Each sequence number posted by the copier owns two entries of one
// inferable RAM, {seq, half}: half 0 for the keypoint's first record, half
// 1 for its second orientation (REQ-ORI-5).  A result is written into its
// entry the cycle the arbiter takes it.  The reader walks the entries in
// order: it waits on an entry until it is written, reads it into the head
// register (first-word fall-through), and moves to half 1 only when the
// first record said a second follows.  A frame end posted as a sequence
// number has no RAM entry: its END word is made from rd_fin_i and
// rd_dropped_i, the in-flight table's view of the sequence being read.
//
// The copier posts only while a sequence number is free (full_o low), so a
// result always has its entry and wr_ready is 1 whenever the octave offers
// one.  Capacity: Slots sequence numbers, read or not yet, 2 * Slots words.
module sift_reorder #(
  parameter int unsigned Slots = 256,
  parameter int unsigned DataW = 1812,
  localparam int unsigned SeqW = $clog2(Slots)
) (
  input  logic             clk_i,
  input  logic             rst_ni,
  // posting: the copier takes sequence number seq_o for a job or a frame end
  output logic [SeqW-1:0]  seq_o,
  output logic             full_o,
  input  logic             post_i,
  input  logic             post_fin_i,
  // an engine's result, its record assembled: entry {wr_seq_i, wr_half_i}
  input  logic             wr_valid_i,
  input  logic [SeqW-1:0]  wr_seq_i,
  input  logic             wr_half_i,
  input  logic             wr_last_i,   // no second record follows
  input  logic [DataW-1:0] wr_data_i,
  // the reader's sequence number, and what the in-flight table says of it
  output logic [SeqW-1:0]  rd_seq_o,
  output logic             pending_o,   // posted sequence numbers not yet read
  input  logic             rd_fin_i,
  input  logic             rd_dropped_i,
  // the head: {end, dropped, data}
  output logic             head_valid_o,
  output logic             head_next_o, // an entry is written, not yet in the head
  input  logic             pop_i,
  output logic [DataW+1:0] head_data_o
);

  (* no_rw_check *)
  logic [DataW-1:0] mem[2 * Slots];
  logic [SeqW-1:0] seq_q, rd_seq_q;
  logic rd_half_q;
  logic [Slots-1:0] done0_q, done1_q, last_q;
  logic head_q, head_fin_q, head_drop_q;
  logic [DataW-1:0] head_word_q;

  logic avail, load, pop, rd_last;
  assign pending_o = seq_q != rd_seq_q;
  // The entry being read is written (a frame end is written when posted).
  assign avail = pending_o && (rd_half_q ? done1_q[rd_seq_q] : done0_q[rd_seq_q]);
  assign pop = pop_i && head_q;
  assign load = avail && (!head_q || pop);
  assign rd_last = rd_fin_i || rd_half_q || last_q[rd_seq_q];

  always_ff @(posedge clk_i) begin
    if (wr_valid_i) mem[{wr_seq_i, wr_half_i}] <= wr_data_i;
    if (load) head_word_q <= mem[{rd_seq_q, rd_half_q}];
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      seq_q       <= '0;
      rd_seq_q    <= '0;
      rd_half_q   <= 1'b0;
      done0_q     <= '0;
      done1_q     <= '0;
      last_q      <= '0;
      head_q      <= 1'b0;
      head_fin_q  <= 1'b0;
      head_drop_q <= 1'b0;
    end else begin
      if (post_i) seq_q <= seq_q + 1'b1;
      if (post_i && post_fin_i) done0_q[seq_q] <= 1'b1;
      if (wr_valid_i) begin
        if (wr_half_i) begin
          done1_q[wr_seq_i] <= 1'b1;
        end else begin
          done0_q[wr_seq_i] <= 1'b1;
          last_q[wr_seq_i]  <= wr_last_i;
        end
      end
      if (load) begin
        head_fin_q  <= rd_fin_i;
        head_drop_q <= rd_fin_i && rd_dropped_i;
        if (rd_half_q) done1_q[rd_seq_q] <= 1'b0;
        else done0_q[rd_seq_q] <= 1'b0;
        if (rd_last) begin
          rd_seq_q  <= rd_seq_q + 1'b1;
          rd_half_q <= 1'b0;
        end else begin
          rd_half_q <= 1'b1;
        end
      end
      if (load) head_q <= 1'b1;
      else if (pop) head_q <= 1'b0;
    end
  end

  assign seq_o        = seq_q;
  assign rd_seq_o     = rd_seq_q;
  assign full_o       = (seq_q - rd_seq_q) == SeqW'(Slots - 1);
  assign head_valid_o = head_q;
  assign head_next_o  = avail;
  assign head_data_o  = head_fin_q ? {1'b1, head_drop_q, {DataW{1'b0}}}
                                   : {2'b00, head_word_q};

  // Simulation checks (Verilator --assert), not in synthesis nor in the
  // fault-injection build, where an upset may break them (REQ-FI-4).
  // verilog_format: off  (the formatter splits labelled concurrent assertions)
`ifndef SYNTHESIS
`ifndef SIFTQUAL_FI
  // Checked from the first clock after reset (sampling rst_ni itself would
  // make it a synchronous net too).
  logic chk_on_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      chk_on_q <= 1'b0;
    end else begin
      chk_on_q <= 1'b1;
    end
  end
  // A result's entry is one posted and not yet read, and written once.
  WrPosted_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      wr_valid_i |-> SeqW'(wr_seq_i - rd_seq_q) < SeqW'(seq_q - rd_seq_q))
    else $error("sift_reorder: result for sequence %0d outside the posted window", wr_seq_i);
  WrOnce_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      wr_valid_i |-> !(wr_half_i ? done1_q[wr_seq_i] : done0_q[wr_seq_i]))
    else $error("sift_reorder: entry %0d.%0d written twice", wr_seq_i, wr_half_i);
  NoPostFull_A: assert property (@(posedge clk_i) disable iff (!chk_on_q) post_i |-> !full_o)
    else $error("sift_reorder: post while every sequence number is taken");
`endif
`endif
  // verilog_format: on

  if (Slots < 2 || (Slots & (Slots - 1)) != 0) begin : g_bad_slots
    $fatal(1, "sift_reorder: Slots %0d is not a power of two >= 2", Slots);
  end

endmodule
