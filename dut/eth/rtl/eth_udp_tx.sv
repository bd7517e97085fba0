// Ethernet II / IPv4 / UDP transmitter, 8-bit AXI4-Stream.
//
// One header descriptor and the UDP payload bytes in, one Ethernet frame
// (wire order from the destination MAC, no preamble, no FCS) out; in the
// manner of verilog-ethernet's udp_ip_tx + eth_axis_tx, folded into one
// block because the only IPv4 variant needed has no options and no UDP
// checksum (dut/SPEC.md REQ-TX-2..4).
//
// The descriptor's payload length is authoritative: it is in the IPv4 and
// UDP headers before the first payload byte arrives.  A payload of 0 bytes
// has no beat.  When s_tlast_i disagrees with the length, the frame still
// leaves with the announced length, so the receiver never sees a
// malformed frame and this block never hangs: an early tlast fills the rest
// with zeros, a missing one discards the excess bytes up to and including
// tlast after the frame.  Either case pulses err_payload_o.
//
// Every output bit comes from a register, and no input-to-output
// combinational path exists: m_tready feeds flops only (a two-entry skid
// stage), so the block can sit between any two pipelines.
//
// Tmr = 1 (dut/SPEC.md REQ-HARD-1): every flop is a prim_tmr_reg
// (triplicated, the vote fed back); the block holds no wide datapath.
module eth_udp_tx #(
  parameter bit          Tmr           = 1'b0,
  parameter int unsigned Ttl           = 64,
  // Frames shorter than this are zero-padded (REQ-TX-2: 60, no FCS).
  parameter int unsigned MinFrameBytes = 60
) (
  input  logic        clk_i,
  input  logic        rst_ni,

  // Header descriptor; fields are sampled with s_hdr_valid_i & s_hdr_ready_o.
  input  logic        s_hdr_valid_i,
  output logic        s_hdr_ready_o,
  input  logic [47:0] s_eth_dst_mac_i,     // first wire byte in 47:40
  input  logic [47:0] s_eth_src_mac_i,
  input  logic [31:0] s_ip_src_ip_i,       // first octet in 31:24
  input  logic [31:0] s_ip_dst_ip_i,
  input  logic [15:0] s_ip_identification_i,
  input  logic [15:0] s_udp_src_port_i,
  input  logic [15:0] s_udp_dst_port_i,
  // At most 65507, the most an IPv4 total length can describe.
  input  logic [15:0] s_udp_payload_len_i,

  // UDP payload bytes.
  input  logic [7:0]  s_tdata_i,
  input  logic        s_tvalid_i,
  output logic        s_tready_o,
  input  logic        s_tlast_i,

  // Ethernet frame bytes.
  output logic [7:0]  m_tdata_o,
  output logic        m_tvalid_o,
  input  logic        m_tready_i,
  output logic        m_tlast_o,

  output logic        busy_o,
  output logic        err_payload_o,
  output logic        tmr_err_o
);

  localparam int unsigned HdrBytes = 42;  // 14 Ethernet + 20 IPv4 + 8 UDP
  // Byte counter over the longest frame: 42 + 65507 bytes.
  localparam int unsigned CntW = 17;
  localparam logic [CntW-1:0] MinFrame = CntW'(MinFrameBytes);
  localparam logic [CntW-1:0] HdrLast = CntW'(HdrBytes - 1);
  localparam logic [7:0] TtlByte = 8'(Ttl);
  localparam logic [15:0] IpVerIhl = 16'h4500;  // version 4, IHL 5, DSCP/ECN 0
  localparam logic [15:0] IpFlags = 16'h4000;  // DF, fragment offset 0
  localparam logic [7:0] IpProtoUdp = 8'd17;

  typedef enum logic [2:0] {
    StIdle,
    StHeader,
    StPayload,
    StPad,
    StDrop
  } state_e;

  state_e state_q, state_d;

  logic [47:0] dst_mac_q, src_mac_q;
  logic [31:0] src_ip_q, dst_ip_q;
  logic [15:0] ident_q, src_port_q, dst_port_q, pay_len_q;
  logic [15:0] ip_csum_q;
  logic [CntW-1:0] cnt_q, cnt_d;  // index of the next frame byte
  logic [CntW-1:0] frame_last_q;          // index of the frame's last byte
  logic [CntW-1:0] pay_last_q;            // index of the last payload byte
  logic drop_q, drop_d;  // tlast still to come after the frame
  logic err_q, err_d;

  logic hdr_fire;
  assign s_hdr_ready_o = (state_q == StIdle);
  assign hdr_fire      = s_hdr_valid_i && s_hdr_ready_o;

  // Internal byte stream into the skid stage.  int_ready_q says whether
  // the stage can take a byte this cycle; it is registered so m_tready_i
  // reaches no input ready.
  logic       int_ready_q;
  logic       int_valid;
  logic [7:0] int_data;
  logic       int_last;

  logic [15:0] ip_total_len, udp_len;
  assign udp_len      = pay_len_q + 16'd8;
  assign ip_total_len = pay_len_q + 16'd28;

  // The header checksum depends only on registered descriptor fields, so
  // a free-running register settles one cycle after the descriptor, long
  // before byte 24 (its first byte) is due.
  logic [19:0] ip_sum;
  logic [16:0] ip_sum_f1;
  logic [15:0] ip_sum_f2;
  always_comb begin
    ip_sum = 20'(IpVerIhl) + 20'(ip_total_len) + 20'(ident_q) + 20'(IpFlags)
           + 20'({TtlByte, IpProtoUdp})
           + 20'(src_ip_q[31:16]) + 20'(src_ip_q[15:0])
           + 20'(dst_ip_q[31:16]) + 20'(dst_ip_q[15:0]);
    // Two end-around-carry folds suffice: the first leaves at most 0x1000E.
    ip_sum_f1 = 17'(ip_sum[15:0]) + 17'(ip_sum[19:16]);
    ip_sum_f2 = ip_sum_f1[15:0] + 16'(ip_sum_f1[16]);
  end

  logic [HdrBytes*8-1:0] hdr_bytes;
  assign hdr_bytes = {
    dst_mac_q,
    src_mac_q,
    16'h0800,
    IpVerIhl,
    ip_total_len,
    ident_q,
    IpFlags,
    TtlByte,
    IpProtoUdp,
    ip_csum_q,
    src_ip_q,
    dst_ip_q,
    src_port_q,
    dst_port_q,
    udp_len,
    16'h0000
  };

  logic [5:0] hdr_idx;
  logic [7:0] hdr_byte;
  assign hdr_idx  = cnt_q[5:0];
  assign hdr_byte = hdr_bytes[(HdrBytes - 1 - 32'(hdr_idx)) * 8 +: 8];

  logic byte_last;
  assign byte_last  = (cnt_q == frame_last_q);
  assign s_tready_o = int_ready_q && (state_q == StPayload || state_q == StDrop);

  always_comb begin
    state_d   = state_q;
    cnt_d     = cnt_q;
    drop_d    = drop_q;
    err_d     = 1'b0;
    int_valid = 1'b0;
    int_data  = 8'h00;
    int_last  = 1'b0;

    unique case (state_q)
      StIdle: begin
        if (hdr_fire) begin
          state_d = StHeader;
          cnt_d   = '0;
          drop_d  = 1'b0;
        end
      end
      StHeader, StPayload, StPad: begin
        if (int_ready_q && (state_q != StPayload || s_tvalid_i)) begin
          int_valid = 1'b1;
          int_data  = (state_q == StHeader)  ? hdr_byte :
                      (state_q == StPayload) ? s_tdata_i : 8'h00;
          int_last  = byte_last;
          cnt_d     = cnt_q + 1'b1;
          if (state_q == StPayload) begin
            if (s_tlast_i && cnt_q != pay_last_q) begin
              err_d = 1'b1;
            end else if (!s_tlast_i && cnt_q == pay_last_q) begin
              drop_d = 1'b1;
              err_d  = 1'b1;
            end
          end
          if (byte_last) begin
            state_d = drop_d ? StDrop : StIdle;
          end else if (state_q == StHeader && cnt_q == HdrLast) begin
            state_d = (pay_len_q == '0) ? StPad : StPayload;
          end else if (state_q == StPayload && (s_tlast_i || cnt_q == pay_last_q)) begin
            state_d = StPad;
          end
        end
      end
      StDrop: begin
        if (s_tvalid_i && s_tready_o && s_tlast_i) begin
          state_d = StIdle;
        end
      end
      default: state_d = StIdle;
    endcase
  end

  logic [CntW-1:0] pay_last_in, frame_last_in;
  assign pay_last_in = CntW'(HdrBytes) + CntW'(s_udp_payload_len_i) - 1'b1;
  // Headers alone reach 42 bytes, so a minimum up to that never pads.
  if (MinFrameBytes > HdrBytes) begin : g_pad
    assign frame_last_in = (pay_last_in < MinFrame - 1'b1) ? MinFrame - 1'b1 : pay_last_in;
  end else begin : g_no_pad
    assign frame_last_in = pay_last_in;
  end

  // Descriptor fields, loaded on hdr_fire.
  logic [47:0] dst_mac_d, src_mac_d;
  logic [31:0] src_ip_d, dst_ip_d;
  logic [15:0] ident_d, src_port_d, dst_port_d, pay_len_d;
  logic [CntW-1:0] pay_last_d, frame_last_d;

  always_comb begin
    dst_mac_d    = hdr_fire ? s_eth_dst_mac_i       : dst_mac_q;
    src_mac_d    = hdr_fire ? s_eth_src_mac_i       : src_mac_q;
    src_ip_d     = hdr_fire ? s_ip_src_ip_i         : src_ip_q;
    dst_ip_d     = hdr_fire ? s_ip_dst_ip_i         : dst_ip_q;
    ident_d      = hdr_fire ? s_ip_identification_i : ident_q;
    src_port_d   = hdr_fire ? s_udp_src_port_i      : src_port_q;
    dst_port_d   = hdr_fire ? s_udp_dst_port_i      : dst_port_q;
    pay_len_d    = hdr_fire ? s_udp_payload_len_i   : pay_len_q;
    pay_last_d   = hdr_fire ? pay_last_in           : pay_last_q;
    frame_last_d = hdr_fire ? frame_last_in         : frame_last_q;
  end

  assign busy_o        = (state_q != StIdle) || m_tvalid_o;
  assign err_payload_o = err_q;

  // Skid stage (the output register and one spare), as in verilog-ethernet:
  // the producer may push one byte per cycle while int_ready_q is high; the
  // spare absorbs the byte already committed when m_tready_i falls.
  logic [7:0] out_data_q, tmp_data_q;
  logic out_valid_q, tmp_valid_q;
  logic out_last_q, tmp_last_q;
  logic out_valid_d, tmp_valid_d;
  logic int_to_out, int_to_tmp, tmp_to_out;
  logic int_ready_early;

  assign int_ready_early = m_tready_i || (!tmp_valid_q && (!out_valid_q || !int_valid));

  always_comb begin
    out_valid_d = out_valid_q;
    tmp_valid_d = tmp_valid_q;
    int_to_out  = 1'b0;
    int_to_tmp  = 1'b0;
    tmp_to_out  = 1'b0;
    if (int_ready_q) begin
      if (m_tready_i || !out_valid_q) begin
        out_valid_d = int_valid;
        int_to_out  = 1'b1;
      end else begin
        tmp_valid_d = int_valid;
        int_to_tmp  = 1'b1;
      end
    end else if (m_tready_i) begin
      out_valid_d = tmp_valid_q;
      tmp_valid_d = 1'b0;
      tmp_to_out  = 1'b1;
    end
  end

  logic [7:0] out_data_d, tmp_data_d;
  logic out_last_d, tmp_last_d;

  always_comb begin
    out_data_d = out_data_q;
    out_last_d = out_last_q;
    tmp_data_d = tmp_data_q;
    tmp_last_d = tmp_last_q;
    if (int_to_out) begin
      out_data_d = int_data;
      out_last_d = int_last;
    end else if (tmp_to_out) begin
      out_data_d = tmp_data_q;
      out_last_d = tmp_last_q;
    end
    if (int_to_tmp) begin
      tmp_data_d = int_data;
      tmp_last_d = int_last;
    end
  end

  // ---- Flops (TMR at Tmr = 1) ----------------------------------------------
  //
  // One prim_tmr_reg per fault-site class (fault_injection/sites.py): the
  // addresses and ports of the descriptor are configuration, the rest is
  // control (the FSM at the low end, so its bits are the register's bit 0
  // up).

  typedef struct packed {
    logic [15:0] dst_port;
    logic [15:0] src_port;
    logic [31:0] dst_ip;
    logic [31:0] src_ip;
    logic [47:0] src_mac;
    logic [47:0] dst_mac;
  } eth_cfg_t;

  eth_cfg_t cfg_d, cfg_q;
  logic cfg_mm;

  assign cfg_d.dst_port = dst_port_d;
  assign cfg_d.src_port = src_port_d;
  assign cfg_d.dst_ip   = dst_ip_d;
  assign cfg_d.src_ip   = src_ip_d;
  assign cfg_d.src_mac  = src_mac_d;
  assign cfg_d.dst_mac  = dst_mac_d;

  prim_tmr_reg #(
    .Width($bits(eth_cfg_t)),
    .Tmr  (Tmr)
  ) u_cfg_reg (
    .clk_i,
    .rst_ni,
    .d_i       (cfg_d),
    .q_o       (cfg_q),
    .mismatch_o(cfg_mm)
  );

  assign dst_port_q = cfg_q.dst_port;
  assign src_port_q = cfg_q.src_port;
  assign dst_ip_q   = cfg_q.dst_ip;
  assign src_ip_q   = cfg_q.src_ip;
  assign src_mac_q  = cfg_q.src_mac;
  assign dst_mac_q  = cfg_q.dst_mac;

  typedef struct packed {
    logic            tmp_last;
    logic [7:0]      tmp_data;
    logic            out_last;
    logic [7:0]      out_data;
    logic            tmp_valid;
    logic            out_valid;
    logic            int_ready;
    logic [15:0]     ip_csum;
    logic [15:0]     pay_len;
    logic [15:0]     ident;
    logic            err;
    logic            drop;
    logic [CntW-1:0] pay_last;
    logic [CntW-1:0] frame_last;
    logic [CntW-1:0] cnt;
    state_e          state;
  } ctrl_t;

  ctrl_t ctrl_d, ctrl_q;
  logic ctrl_mm;

  assign ctrl_d.tmp_last   = tmp_last_d;
  assign ctrl_d.tmp_data   = tmp_data_d;
  assign ctrl_d.out_last   = out_last_d;
  assign ctrl_d.out_data   = out_data_d;
  assign ctrl_d.tmp_valid  = tmp_valid_d;
  assign ctrl_d.out_valid  = out_valid_d;
  assign ctrl_d.int_ready  = int_ready_early;
  assign ctrl_d.ip_csum    = ~ip_sum_f2;
  assign ctrl_d.pay_len    = pay_len_d;
  assign ctrl_d.ident      = ident_d;
  assign ctrl_d.err        = err_d;
  assign ctrl_d.drop       = drop_d;
  assign ctrl_d.pay_last   = pay_last_d;
  assign ctrl_d.frame_last = frame_last_d;
  assign ctrl_d.cnt        = cnt_d;
  assign ctrl_d.state      = state_d;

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

  assign tmp_last_q   = ctrl_q.tmp_last;
  assign tmp_data_q   = ctrl_q.tmp_data;
  assign out_last_q   = ctrl_q.out_last;
  assign out_data_q   = ctrl_q.out_data;
  assign tmp_valid_q  = ctrl_q.tmp_valid;
  assign out_valid_q  = ctrl_q.out_valid;
  assign int_ready_q  = ctrl_q.int_ready;
  assign ip_csum_q    = ctrl_q.ip_csum;
  assign pay_len_q    = ctrl_q.pay_len;
  assign ident_q      = ctrl_q.ident;
  assign err_q        = ctrl_q.err;
  assign drop_q       = ctrl_q.drop;
  assign pay_last_q   = ctrl_q.pay_last;
  assign frame_last_q = ctrl_q.frame_last;
  assign cnt_q        = ctrl_q.cnt;
  assign state_q      = ctrl_q.state;

  assign tmr_err_o = cfg_mm | ctrl_mm;

  assign m_tdata_o  = out_data_q;
  assign m_tvalid_o = out_valid_q;
  assign m_tlast_o  = out_last_q;

  // ---- Checks ---------------------------------------------------------------

  // Parameters: TTL is one header byte; a minimum frame beyond the largest
  // untagged frame (1514 bytes without FCS) makes no sense.
  if (Ttl > 255) begin : g_bad_ttl
    $fatal(1, "eth_udp_tx: Ttl %0d does not fit the 8-bit TTL field", Ttl);
  end
  if (MinFrameBytes > 1514) begin : g_bad_min_frame
    $fatal(1, "eth_udp_tx: MinFrameBytes %0d exceeds 1514", MinFrameBytes);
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

  HdrHold_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      s_hdr_valid_i && !s_hdr_ready_o |=> s_hdr_valid_i && $stable({s_eth_dst_mac_i,
      s_eth_src_mac_i, s_ip_src_ip_i, s_ip_dst_ip_i, s_ip_identification_i, s_udp_src_port_i,
      s_udp_dst_port_i, s_udp_payload_len_i}))
    else $error("eth_udp_tx: header descriptor dropped or changed while not accepted");
  SHold_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      s_tvalid_i && !s_tready_o |=> s_tvalid_i && $stable({s_tdata_i, s_tlast_i}))
    else $error("eth_udp_tx: payload beat dropped or changed while not accepted");
  MHold_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      m_tvalid_o && !m_tready_i |=> m_tvalid_o && $stable({m_tdata_o, m_tlast_o}))
    else $error("eth_udp_tx: output beat dropped or changed while not accepted");
  State_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      state_q inside {StIdle, StHeader, StPayload, StPad, StDrop})
    else $error("eth_udp_tx: illegal state %0d", state_q);
  // The spare register holds a byte only behind a full output register.
  Skid_A: assert property (@(posedge clk_i) disable iff (!chk_on_q) tmp_valid_q |-> out_valid_q)
    else $error("eth_udp_tx: spare byte without an output byte");
`endif
`endif
// verilog_format: on

endmodule
