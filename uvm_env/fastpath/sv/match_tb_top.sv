// Fast-transport testbench top of match_top (uvm_env/README.md, "fast").
//
// Simulation only.  The clock is generated here (Verilator --timing), so no
// VPI callback runs per edge: cocotb only wakes on the few control signals
// below.  Every cycle-level action is a DPI-C call into
// uvm_env/fastpath/c/sq_fastpath.cpp, whose queues Python fills and empties
// through ctypes in the same process:
//   * keypoint-stream source: a new beat is pulled from the C queue on the
//     edge that accepts the previous one (or when none is offered), so the
//     stream runs at full rate like the plain C++ harness;
//   * Ethernet sink: every accepted byte is pushed to C, tlast closes the
//     frame; tready follows the seeded stall pattern computed in C;
//   * register port: one queued operation per cycle, reads complete two
//     edges after issue (REQ-REG-1: rdata holds the previous cycle's address).
// VPI-visible (ports.vlt of the build): rst_ni, cycles, frames_done,
// reads_done, src_empty.  Everything else stays optimised.
module match_tb_top #(
  parameter int unsigned LimitMax = 4096,
  parameter int unsigned P = 1
) ();
  import match_pkg::RecordW;
  import match_pkg::ScoreW;

  // Returns 1 with a beat loaded, 0 when beats wait behind register writes,
  // -1 when the queue is empty.  fire: the previous beat was accepted.
  import "DPI-C" function int sq_kp_next(input int fire, output int kind, output int score,
                                         output bit [RecordW-1:0] data);
  // Returns 1 when this byte closed a frame (tlast).
  import "DPI-C" function int sq_eth_byte(input int data, input int last);
  import "DPI-C" function int sq_eth_ready();
  // A reset cycle: the partial output frame and any offered beat are dropped.
  import "DPI-C" function void sq_reset_cycle();
  // Returns 1 when an operation is issued this cycle.
  import "DPI-C" function int sq_reg_next(output int we, output int addr, output int wdata);
  import "DPI-C" function void sq_reg_result(input int rdata);

  // ---- VPI-visible control and status ------------------------------------
  logic        clk_i = 1'b0;
  logic        rst_ni = 1'b0;        // written by Python
  logic [63:0] cycles = '0;          // rising edges since time 0
  logic [31:0] frames_done = '0;     // +1 per Ethernet frame closed in C
  logic [31:0] reads_done = '0;      // +1 per register read result in C
  logic        src_empty = 1'b1;     // no beat offered and none queued

  // 10 ns cycle (the other cocotb tests' period) generated here under
  // --timing: no VPI callback per edge.  A variant that lets the clock fall
  // in the rising edge's own time step (one time step per cycle) measured no
  // better within the noise (fastpath/README.md) and hides the edges from
  // VPI, so a Python RisingEdge(clk_i) would never fire; hence two steps.
  always #5 clk_i = ~clk_i;

  // ---- DUT ----------------------------------------------------------------
  logic               kp_valid = 1'b0, kp_ready;
  logic [1:0]         kp_kind = '0;
  logic [RecordW-1:0] kp_data = '0;
  logic [ScoreW-1:0]  kp_score = '0;
  logic [7:0]         eth_tdata;
  logic               eth_tvalid, eth_tlast;
  logic               eth_tready = 1'b1;
  logic               reg_we = 1'b0;
  logic [7:0]         reg_addr = '0;
  logic [31:0]        reg_wdata = '0, reg_rdata;

  match_top #(
    .LimitMax(LimitMax),
    .P       (P)
  ) u_dut (
    .clk_i,
    .rst_ni,
    .kp_valid_i  (kp_valid),
    .kp_ready_o  (kp_ready),
    .kp_kind_i   (kp_kind),
    .kp_data_i   (kp_data),
    .kp_score_i  (kp_score),
    .eth_tdata_o (eth_tdata),
    .eth_tvalid_o(eth_tvalid),
    .eth_tready_i(eth_tready),
    .eth_tlast_o (eth_tlast),
    .reg_we_i    (reg_we),
    .reg_addr_i  (reg_addr),
    .reg_wdata_i (reg_wdata),
    .reg_rdata_o (reg_rdata),
    .cfg_clamp_i (1'b0),
    .tmr_err_i   (1'b0)
  );

  // ---- transactors ----------------------------------------------------------
  logic rd_s1 = 1'b0, rd_s2 = 1'b0;  // a read issued one / two edges ago

  always @(posedge clk_i) begin : tb
    int                 got, kind, score, we, addr, wdata;
    bit [RecordW-1:0]   data;
    logic               fire;
    cycles <= cycles + 64'd1;
    if (!rst_ni) begin
      // REQ-KPS-3: a frame cut by reset is left unfinished.
      sq_reset_cycle();
      kp_valid  <= 1'b0;
      src_empty <= 1'b1;
      reg_we <= 1'b0;
      rd_s1  <= 1'b0;
      rd_s2  <= 1'b0;
    end else begin
      // Source first: beats queued after a register write see it issued on an
      // earlier edge, so the write lands before the frame samples the registers.
      fire = kp_valid && kp_ready;
      if (!kp_valid || fire) begin
        got = sq_kp_next(int'(fire), kind, score, data);
        kp_valid  <= got == 1;
        src_empty <= got == -1;
        if (got == 1) begin
          kp_kind <= kind[1:0];
          kp_data <= data;
          kp_score <= score[ScoreW-1:0];
        end
      end

      if (eth_tvalid && eth_tready) begin
        if (sq_eth_byte(int'(eth_tdata), int'(eth_tlast)) != 0) frames_done <= frames_done + 32'd1;
      end
      eth_tready <= sq_eth_ready() != 0;

      if (rd_s2) begin
        sq_reg_result(int'(reg_rdata));
        reads_done <= reads_done + 32'd1;
      end
      rd_s2 <= rd_s1;
      if (sq_reg_next(we, addr, wdata) != 0) begin
        reg_we    <= we != 0;
        reg_addr  <= addr[7:0];
        reg_wdata <= wdata;
        rd_s1     <= we == 0;
      end else begin
        reg_we <= 1'b0;
        rd_s1  <= 1'b0;
      end
    end
  end
endmodule
