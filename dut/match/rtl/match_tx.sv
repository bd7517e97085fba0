// SQ output packetizer of the matching core (dut/SPEC.md REQ-TX-1..8).
//
// One job per frame: the frame's stored records (read from the current
// bank) in KEYPOINTS packets, the match FIFO in MATCHES packets, then one
// FRAME_END.  Each packet is a descriptor plus payload bytes for
// eth_udp_tx (dut/eth/rtl, instantiated here, so it belongs in every file
// list with match_tx), which adds the Ethernet/IPv4/UDP headers and owns
// the AXI4-Stream output register.
//
// Records are prefetched into a two-deep buffer (one being sent, one
// waiting) that runs ahead of the packets over the frame's slots, so a
// bank latency of up to a record's 225 byte times costs no output cycle.
//
// The frame's flags (meta_i.flags, SOF | EOF: REQ-KPS-4) go into every SQ
// header and, when non-zero, are OR-ed into bit 1798 of every record as its
// first byte leaves; the bank keeps the record the detector sent.
//
// Tmr = 1 (REQ-HARD-1): every flop but the two 1800-bit record buffers
// front_q and back_q (datapath, REQ-HARD-2) is a prim_tmr_reg, here and in
// eth_udp_tx.
module match_tx
  import match_pkg::*;
#(
  parameter int unsigned LimitMax = 4096,
  parameter bit          Tmr = 1'b0,
  localparam int unsigned CntW  = $clog2(LimitMax + 1),
  localparam int unsigned SlotW = $clog2(LimitMax)
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  // one frame's output job (REQ-TX-1); fields valid in the start_i cycle
  input  logic        start_i,      // one-cycle pulse, only when !busy_o
  input  frame_meta_t meta_i,
  input  cfg_t        cfg_i,        // frame-latched configuration; only tx_* fields used
  input  logic [CntW-1:0] n_records_i,  // stored keypoints of the frame: slots 0..n-1
  input  logic [CntW-1:0] n_matches_i,  // matches of the frame waiting in the match FIFO
  input  frame_end_t  frame_end_i,
  // busy_o: from start_i until the FRAME_END packet's last byte is accepted
  output logic        busy_o,
  output logic        done_o,       // one-cycle pulse when that byte is accepted
  // stored-record read port of the current bank; one request outstanding at a time,
  // rec_valid_i comes any number of cycles after rec_req_o (the bank has a fixed latency,
  // the top may add more)
  output logic        rec_req_o,
  output logic [SlotW-1:0] rec_slot_o,
  input  logic        rec_valid_i,
  input  record_t     rec_data_i,
  // match FIFO, first-word fall-through
  input  logic        m_valid_i,
  input  match_t      m_data_i,
  output logic        m_pop_o,
  // Ethernet frames out (AXI4-Stream, 8 bit, wire order, no FCS)
  output logic [7:0]  eth_tdata_o,
  output logic        eth_tvalid_o,
  input  logic        eth_tready_i,
  output logic        eth_tlast_o,
  // statistics: one pulse per Ethernet frame whose last byte was accepted, with its length
  output logic        pkt_sent_o,
  output logic [11:0] pkt_bytes_o,
  output logic        tmr_err_o
);

  localparam int unsigned RecBytes = RecordW / 8;  // 225, REQ-REC-2
  localparam int unsigned SqHdrBytes = 16;  // REQ-TX-5
  localparam int unsigned ItemBytes = 16;  // match and FRAME_END records
  localparam int unsigned MaxKpPer = (2047 - SqHdrBytes) / RecBytes;  // 9
  localparam int unsigned PerW = 7;  // up to (2047 - 16) / 16 = 126
  localparam int unsigned PayW = 11;  // payload bytes, at most 2041
  // Bit 1798 in a record's first byte on the wire (bits 1799..1792, REQ-REC-2).
  localparam int unsigned FlagByteBit = FlaggedBit - (RecordW - 8);

  typedef enum logic [1:0] {
    PktKeypoints = 2'd1,
    PktMatches   = 2'd2,
    PktFrameEnd  = 2'd3
  } pkt_e;

  typedef enum logic [2:0] {
    StIdle,
    StPlan,     // choose the next packet's type, first and count
    StDesc,     // hand its header descriptor to eth_udp_tx
    StPayload,  // SQ header and records
    StWaitEnd   // FRAME_END handed over; wait for its last byte on the wire
  } state_e;

  state_e state_q, state_d;

  // ---- Job, latched at start_i -------------------------------------------

  frame_meta_t     meta_q;
  frame_end_t      fend_q;
  logic [CntW-1:0] n_rec_q, n_match_q;
  logic [47:0] src_mac_q, dst_mac_q;
  logic [31:0] src_ip_q, dst_ip_q;
  logic [15:0] src_port_q, dst_port_q;
  logic [10:0]     max_payload_q;

  logic start;
  assign start = start_i && (state_q == StIdle);

  // REQ-TX-6 records per packet.  A comparator chain instead of a divider;
  // a tx_max_payload below 241 (never after match_regs' saturation) still
  // gives one per packet, so a bad value cannot stall the core.
  logic [PerW-1:0] kp_per, match_per;
  always_comb begin
    kp_per = PerW'(1);
    for (int unsigned k = 2; k <= MaxKpPer; k++) begin
      if (32'(max_payload_q) >= SqHdrBytes + k * RecBytes) begin
        kp_per = PerW'(k);
      end
    end
    // (p - 16) / 16 is p / 16 - 1: a shift, no divider either.
    match_per = (max_payload_q[10:4] >= 7'd2) ? max_payload_q[10:4] - 7'd1 : PerW'(1);
  end

  // ---- Packet plan --------------------------------------------------------

  pkt_e ptype_q, plan_type;
  logic [CntW-1:0] first_q, plan_first;
  logic [PerW-1:0] count_q, plan_count;
  logic [PayW-1:0] pay_last_q, plan_pay_last;
  logic [15:0] seq_q, ident_q;

  // The next packet after (ptype_q, first_q, count_q); a job starts from
  // an empty KEYPOINTS packet at 0, so the first plan is the same step.
  logic [CntW:0] kp_next, m_next, kp_left, m_left;
  always_comb begin
    kp_next = (CntW+1)'(first_q) + (CntW+1)'(count_q);
    m_next  = (ptype_q == PktMatches) ? kp_next : '0;
    kp_left = (CntW+1)'(n_rec_q) - kp_next;
    m_left  = (CntW+1)'(n_match_q) - m_next;
    if (ptype_q == PktKeypoints && kp_next < (CntW + 1)'(n_rec_q)) begin
      plan_type  = PktKeypoints;
      plan_first = CntW'(kp_next);
      plan_count = (kp_left < (CntW+1)'(kp_per)) ? PerW'(kp_left) : kp_per;
    end else if (ptype_q != PktFrameEnd && m_next < (CntW + 1)'(n_match_q)) begin
      plan_type  = PktMatches;
      plan_first = CntW'(m_next);
      plan_count = (m_left < (CntW+1)'(match_per)) ? PerW'(m_left) : match_per;
    end else begin
      plan_type  = PktFrameEnd;
      plan_first = '0;
      plan_count = PerW'(1);
    end
    unique case (plan_type)
      PktKeypoints: plan_pay_last = PayW'(SqHdrBytes - 1) + PayW'(plan_count) * PayW'(RecBytes);
      PktMatches:   plan_pay_last = PayW'(SqHdrBytes - 1) + PayW'({plan_count, 4'b0000});
      default: plan_pay_last = PayW'(SqHdrBytes + ItemBytes - 1);
    endcase
  end

  // ---- Payload byte stream into eth_udp_tx --------------------------------

  logic [PayW-1:0] pay_idx_q;
  logic [7:0]      pay_data;
  logic pay_valid, pay_ready, pay_last, pay_fire, body;
  logic [3:0]      item_byte;

  logic [SqHdrBytes*8-1:0] sq_hdr;
  assign sq_hdr = {
    16'h5351,
    8'd1,
    6'd0,
    ptype_q,
    meta_q.frame_count,
    meta_q.block_id,
    seq_q,
    9'd0,
    count_q,
    16'(first_q),
    meta_q.flags
  };

  logic [ItemBytes*8-1:0] fend_bytes;
  assign fend_bytes = {fend_q, 32'd0};  // REQ-TX-8: reserved u32 = 0

  // Record front buffer (being sent, MSB byte first) and back buffer.
  record_t front_q, back_q;
  logic front_valid_q, back_valid_q;
  logic [7:0] front_cnt_q;

  // REQ-KPS-4: bit 1798 of a record sent is set when the frame is flagged.
  logic [7:0] rec_flag;
  assign rec_flag = 8'((front_cnt_q == '0) && (meta_q.flags != '0)) << FlagByteBit;

  assign body      = (pay_idx_q >= PayW'(SqHdrBytes));
  // Match and FRAME_END items start at payload byte 16, so the low bits of
  // the payload index are the byte within the item.
  assign item_byte = pay_idx_q[3:0];
  assign pay_last  = (pay_idx_q == pay_last_q);

  always_comb begin
    pay_valid = 1'b0;
    pay_data  = 8'h00;
    if (state_q == StPayload) begin
      if (!body) begin
        pay_valid = 1'b1;
        pay_data  = sq_hdr[(SqHdrBytes - 1 - 32'(item_byte)) * 8 +: 8];
      end else begin
        unique case (ptype_q)
          PktKeypoints: begin
            pay_valid = front_valid_q;
            pay_data  = front_q[RecordW-1 -: 8] | rec_flag;
          end
          PktMatches: begin
            pay_valid = m_valid_i;
            pay_data  = m_data_i[(ItemBytes - 1 - 32'(item_byte)) * 8 +: 8];
          end
          default: begin
            pay_valid = 1'b1;
            pay_data  = fend_bytes[(ItemBytes - 1 - 32'(item_byte)) * 8 +: 8];
          end
        endcase
      end
    end
  end

  assign pay_fire = pay_valid && pay_ready;
  assign m_pop_o  = pay_fire && body && (ptype_q == PktMatches) && (item_byte == 4'hf);

  logic kp_fire, front_done, front_load;
  assign kp_fire    = pay_fire && body && (ptype_q == PktKeypoints);
  assign front_done = kp_fire && (front_cnt_q == 8'(RecBytes - 1));
  assign front_load = back_valid_q && (!front_valid_q || front_done);

  // ---- Record prefetch ----------------------------------------------------

  logic [CntW-1:0] rd_slot_q;
  logic            req_pend_q;

  assign rec_req_o  = (state_q != StIdle) && !req_pend_q && !back_valid_q
                      && (rd_slot_q < n_rec_q);
  assign rec_slot_o = rd_slot_q[SlotW-1:0];

  // ---- eth_udp_tx --------------------------------------------------------

  logic hdr_valid, hdr_ready, hdr_fire;
  assign hdr_valid = (state_q == StDesc);
  assign hdr_fire  = hdr_valid && hdr_ready;

  logic eth_fire, last_fire;
  assign eth_fire  = eth_tvalid_o && eth_tready_i;
  assign last_fire = eth_fire && eth_tlast_o;

  logic unused_eth_busy, unused_eth_err;

  logic eth_tmr_err;

  eth_udp_tx #(
    .Tmr(Tmr)
  ) u_eth_udp_tx (
    .clk_i,
    .rst_ni,
    .s_hdr_valid_i         (hdr_valid),
    .s_hdr_ready_o         (hdr_ready),
    .s_eth_dst_mac_i       (dst_mac_q),
    .s_eth_src_mac_i       (src_mac_q),
    .s_ip_src_ip_i         (src_ip_q),
    .s_ip_dst_ip_i         (dst_ip_q),
    .s_ip_identification_i (ident_q),
    .s_udp_src_port_i      (src_port_q),
    .s_udp_dst_port_i      (dst_port_q),
    .s_udp_payload_len_i   (16'(pay_last_q) + 16'd1),
    .s_tdata_i             (pay_data),
    .s_tvalid_i            (pay_valid),
    .s_tready_o            (pay_ready),
    .s_tlast_i             (pay_last),
    .m_tdata_o             (eth_tdata_o),
    .m_tvalid_o            (eth_tvalid_o),
    .m_tready_i            (eth_tready_i),
    .m_tlast_o             (eth_tlast_o),
    .busy_o                (unused_eth_busy),
    .err_payload_o         (unused_eth_err),
    .tmr_err_o             (eth_tmr_err)
  );

  // ---- State machine -----------------------------------------------------

  always_comb begin
    state_d = state_q;
    unique case (state_q)
      StIdle:    if (start) state_d = StPlan;
      StPlan:    state_d = StDesc;
      StDesc:    if (hdr_fire) state_d = StPayload;
      StPayload: begin
        if (pay_fire && pay_last) state_d = (ptype_q == PktFrameEnd) ? StWaitEnd : StPlan;
      end
      // Earlier frames' last bytes left long before: eth_udp_tx holds at
      // most two bytes and FRAME_END's headers alone are 58.
      StWaitEnd: if (last_fire) state_d = StIdle;
      default:   state_d = StIdle;
    endcase
  end

  frame_meta_t     meta_d;
  frame_end_t      fend_d;
  logic [CntW-1:0] n_rec_d;
  logic [CntW-1:0] n_match_d;
  logic [47:0]     src_mac_d;
  logic [47:0]     dst_mac_d;
  logic [31:0]     src_ip_d;
  logic [31:0]     dst_ip_d;
  logic [15:0]     src_port_d;
  logic [15:0]     dst_port_d;
  logic [10:0]     max_payload_d;
  pkt_e            ptype_d;
  logic [CntW-1:0] first_d;
  logic [PerW-1:0] count_d;
  logic [PayW-1:0] pay_last_d;
  logic [PayW-1:0] pay_idx_d;
  logic [15:0]     seq_d;
  logic [15:0]     ident_d;

  always_comb begin
    meta_d = meta_q;
    fend_d = fend_q;
    n_rec_d = n_rec_q;
    n_match_d = n_match_q;
    src_mac_d = src_mac_q;
    dst_mac_d = dst_mac_q;
    src_ip_d = src_ip_q;
    dst_ip_d = dst_ip_q;
    src_port_d = src_port_q;
    dst_port_d = dst_port_q;
    max_payload_d = max_payload_q;
    ptype_d = ptype_q;
    first_d = first_q;
    count_d = count_q;
    pay_last_d = pay_last_q;
    pay_idx_d = pay_idx_q;
    seq_d = seq_q;
    ident_d = ident_q;
    if (start) begin
      meta_d        = meta_i;
      fend_d        = frame_end_i;
      n_rec_d       = n_records_i;
      n_match_d     = n_matches_i;
      src_mac_d     = cfg_i.tx_src_mac;
      dst_mac_d     = cfg_i.tx_dst_mac;
      src_ip_d      = cfg_i.tx_src_ip;
      dst_ip_d      = cfg_i.tx_dst_ip;
      src_port_d    = cfg_i.tx_src_port;
      dst_port_d    = cfg_i.tx_dst_port;
      max_payload_d = cfg_i.tx_max_payload;
      ptype_d       = PktKeypoints;
      first_d       = '0;
      count_d       = '0;
      seq_d         = '0;
    end
    if (state_q == StPlan) begin
      ptype_d    = plan_type;
      first_d    = plan_first;
      count_d    = plan_count;
      pay_last_d = plan_pay_last;
      pay_idx_d  = '0;
    end
    // REQ-TX-3: the identification counts packets since reset, across frames.
    if (hdr_fire) begin
      ident_d = ident_q + 16'd1;
    end
    if (pay_fire) begin
      pay_idx_d = pay_idx_q + 1'b1;
      if (pay_last) begin
        seq_d = seq_q + 16'd1;
      end
    end
  end

  logic [CntW-1:0] rd_slot_d;
  logic            req_pend_d;
  logic            back_valid_d;
  logic            front_valid_d;
  logic [7:0]        front_cnt_d;

  always_comb begin
    rd_slot_d = rd_slot_q;
    req_pend_d = req_pend_q;
    back_valid_d = back_valid_q;
    front_valid_d = front_valid_q;
    front_cnt_d = front_cnt_q;
    if (start) begin
      rd_slot_d = '0;
    end else if (rec_req_o) begin
      rd_slot_d  = rd_slot_q + 1'b1;
      req_pend_d = 1'b1;
    end
    // A response never meets a full back buffer: requests wait for it to empty.
    if (rec_valid_i && req_pend_q) begin
      back_valid_d = 1'b1;
      req_pend_d   = 1'b0;
    end else if (front_load) begin
      back_valid_d = 1'b0;
    end
    if (front_load) begin
      front_valid_d = 1'b1;
      front_cnt_d   = '0;
    end else if (kp_fire) begin
      front_cnt_d   = front_cnt_q + 8'd1;
      front_valid_d = !front_done;
    end
  end

  // The record buffers are datapath: single flops (REQ-HARD-2).
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      back_q  <= '0;
      front_q <= '0;
    end else begin
      if (rec_valid_i && req_pend_q) begin
        back_q <= rec_data_i;
      end
      if (front_load) begin
        front_q <= back_q;
      end else if (kp_fire) begin
        front_q <= {front_q[RecordW-9:0], 8'h00};
      end
    end
  end

  // ---- Status ------------------------------------------------------------

  logic done_q, pkt_sent_q;
  logic [11:0] pkt_bytes_q, byte_cnt_q;

  logic            done_d;
  logic            pkt_sent_d;
  logic [11:0]     pkt_bytes_d;
  logic [11:0]     byte_cnt_d;

  always_comb begin
    pkt_bytes_d = pkt_bytes_q;
    byte_cnt_d = byte_cnt_q;
    done_d     = (state_q == StWaitEnd) && last_fire;
    pkt_sent_d = last_fire;
    if (eth_fire) begin
      // Counted at the output, so the figure includes any padding.
      byte_cnt_d = eth_tlast_o ? 12'd0 : byte_cnt_q + 12'd1;
    end
    if (last_fire) begin
      pkt_bytes_d = byte_cnt_q + 12'd1;
    end
  end

  // ---- Flops (TMR at Tmr = 1) --------------------------------------------
  //
  // One prim_tmr_reg per fault-site class (fault_injection/sites.py): the
  // frame's header fields are configuration, the rest is control.  The
  // state is the low end of ctrl_t, so its bits are the register's bit 0 up.

  typedef struct packed {
    logic [47:0] src_mac;
    logic [47:0] dst_mac;
    logic [31:0] src_ip;
    logic [31:0] dst_ip;
    logic [15:0] src_port;
    logic [15:0] dst_port;
    logic [10:0] max_payload;
  } tx_cfg_t;

  typedef struct packed {
    logic [11:0]     byte_cnt;
    logic [11:0]     pkt_bytes;
    logic            pkt_sent;
    logic            done;
    logic [7:0]      front_cnt;
    logic            front_valid;
    logic            back_valid;
    logic            req_pend;
    logic [CntW-1:0] rd_slot;
    logic [15:0]     ident;
    logic [15:0]     seq;
    logic [PayW-1:0] pay_idx;
    logic [PayW-1:0] pay_last;
    logic [PerW-1:0] count;
    logic [CntW-1:0] first;
    pkt_e            ptype;
    logic [CntW-1:0] n_match;
    logic [CntW-1:0] n_rec;
    frame_end_t      fend;
    frame_meta_t     meta;
    state_e          state;
  } ctrl_t;

  localparam ctrl_t CtrlReset = '{ptype: PktKeypoints, state: StIdle, default: '0};

  tx_cfg_t cfg_d, cfg_q;
  ctrl_t ctrl_d, ctrl_q;
  logic cfg_mm, ctrl_mm;

  assign cfg_d.src_mac     = src_mac_d;
  assign cfg_d.dst_mac     = dst_mac_d;
  assign cfg_d.src_ip      = src_ip_d;
  assign cfg_d.dst_ip      = dst_ip_d;
  assign cfg_d.src_port    = src_port_d;
  assign cfg_d.dst_port    = dst_port_d;
  assign cfg_d.max_payload = max_payload_d;
  assign ctrl_d.byte_cnt    = byte_cnt_d;
  assign ctrl_d.pkt_bytes   = pkt_bytes_d;
  assign ctrl_d.pkt_sent    = pkt_sent_d;
  assign ctrl_d.done        = done_d;
  assign ctrl_d.front_cnt   = front_cnt_d;
  assign ctrl_d.front_valid = front_valid_d;
  assign ctrl_d.back_valid  = back_valid_d;
  assign ctrl_d.req_pend    = req_pend_d;
  assign ctrl_d.rd_slot     = rd_slot_d;
  assign ctrl_d.ident       = ident_d;
  assign ctrl_d.seq         = seq_d;
  assign ctrl_d.pay_idx     = pay_idx_d;
  assign ctrl_d.pay_last    = pay_last_d;
  assign ctrl_d.count       = count_d;
  assign ctrl_d.first       = first_d;
  assign ctrl_d.ptype       = ptype_d;
  assign ctrl_d.n_match     = n_match_d;
  assign ctrl_d.n_rec       = n_rec_d;
  assign ctrl_d.fend        = fend_d;
  assign ctrl_d.meta        = meta_d;
  assign ctrl_d.state       = state_d;

  prim_tmr_reg #(
    .Width($bits(tx_cfg_t)),
    .Tmr  (Tmr)
  ) u_cfg_reg (
    .clk_i,
    .rst_ni,
    .d_i       (cfg_d),
    .q_o       (cfg_q),
    .mismatch_o(cfg_mm)
  );

  prim_tmr_reg #(
    .Width     ($bits(ctrl_t)),
    .ResetValue(CtrlReset),
    .Tmr       (Tmr)
  ) u_ctrl_reg (
    .clk_i,
    .rst_ni,
    .d_i       (ctrl_d),
    .q_o       (ctrl_q),
    .mismatch_o(ctrl_mm)
  );

  assign src_mac_q     = cfg_q.src_mac;
  assign dst_mac_q     = cfg_q.dst_mac;
  assign src_ip_q      = cfg_q.src_ip;
  assign dst_ip_q      = cfg_q.dst_ip;
  assign src_port_q    = cfg_q.src_port;
  assign dst_port_q    = cfg_q.dst_port;
  assign max_payload_q = cfg_q.max_payload;

  assign byte_cnt_q    = ctrl_q.byte_cnt;
  assign pkt_bytes_q   = ctrl_q.pkt_bytes;
  assign pkt_sent_q    = ctrl_q.pkt_sent;
  assign done_q        = ctrl_q.done;
  assign front_cnt_q   = ctrl_q.front_cnt;
  assign front_valid_q = ctrl_q.front_valid;
  assign back_valid_q  = ctrl_q.back_valid;
  assign req_pend_q    = ctrl_q.req_pend;
  assign rd_slot_q     = ctrl_q.rd_slot;
  assign ident_q       = ctrl_q.ident;
  assign seq_q         = ctrl_q.seq;
  assign pay_idx_q     = ctrl_q.pay_idx;
  assign pay_last_q    = ctrl_q.pay_last;
  assign count_q       = ctrl_q.count;
  assign first_q       = ctrl_q.first;
  assign ptype_q       = ctrl_q.ptype;
  assign n_match_q     = ctrl_q.n_match;
  assign n_rec_q       = ctrl_q.n_rec;
  assign fend_q        = ctrl_q.fend;
  assign meta_q        = ctrl_q.meta;
  assign state_q       = ctrl_q.state;

  assign tmr_err_o = cfg_mm | ctrl_mm | eth_tmr_err;

  assign busy_o      = (state_q != StIdle);
  assign done_o      = done_q;
  assign pkt_sent_o  = pkt_sent_q;
  assign pkt_bytes_o = pkt_bytes_q;

  logic unused_cfg;
  assign unused_cfg = ^{cfg_i.ratio_enable, cfg_i.match_threshold, cfg_i.feature_limit,
                        cfg_i.suppress_radius, cfg_i.ratio_q8};

  // ---- Checks ---------------------------------------------------------------

  // Parameters: the slot counters and the SQ header's 16-bit first field.
  if (LimitMax < 2 || (LimitMax & (LimitMax - 1)) != 0 || LimitMax > 65536) begin : g_bad_limit
    $fatal(1, "match_tx: LimitMax %0d is not a power of two in 2..65536", LimitMax);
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

  State_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      state_q inside {StIdle, StPlan, StDesc, StPayload, StWaitEnd})
    else $error("match_tx: illegal state %0d", state_q);
  // One record request outstanding at a time, answered into an empty buffer.
  OneReq_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      rec_req_o |-> !req_pend_q && !back_valid_q)
    else $error("match_tx: record request while one is pending");
  // The match FIFO is popped only when it has a match.
  PopValid_A: assert property (@(posedge clk_i) disable iff (!chk_on_q) m_pop_o |-> m_valid_i)
    else $error("match_tx: pop of an empty match FIFO");
  StartIdle_A: assert property (@(posedge clk_i) disable iff (!chk_on_q) start_i |-> !busy_o)
    else $error("match_tx: start while busy");
  // REQ-KPS-4: a flagged frame's record leaves with bit 1798 set (its first byte),
  // and the frame's metadata holds for the whole job.
  RecFlag_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      kp_fire && front_cnt_q == '0 && meta_q.flags != '0 |-> pay_data[FlagByteBit])
    else $error("match_tx: a record of a flagged frame sent without bit 1798");
  MetaHold_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      state_q != StIdle |=> $stable(meta_q))
    else $error("match_tx: frame metadata changed during the frame's job");
`endif
`endif
// verilog_format: on

endmodule
