// Vertical pass of one blur (REQ-DOG-4): for output row y and column x,
// sum_u K[u] * X[clamp(y+u, 0, H-1), x], exact, with the input value X[y, x]
// (the centre) beside it.  dut/dog/README.md has the timing and the proof
// that the ring needs no second read port.
//
// Output row y needs input rows up to y+R, so it is computed while input row
// v = y+R arrives, one value per input pixel, in the input's cycles.  The
// 2R previous rows sit in a ring of 2R line buffers (dog_ring): the input row
// v overwrites the slot of row v-2R one cycle after that slot's column was
// read.  The last min(R, H) output rows need rows beyond H-1, which do not
// come: a tail counter runs them as virtual rows v = max(R, H)..H-1+R at one
// value per clock from the cycle after the frame's last pixel.  While it
// runs, the next frame's rows 0..R-1 may arrive; they compute nothing (their
// output rows are negative) and so never read the ring; each overwrites a
// column of a row the tail has already read there (the tail is at least as
// far into its rows as the input is into the new frame).  So back-to-back
// frames need no gap and the ring needs one read port.
//
// Each tap's row is found by its age a = v - clamp(v - R + u, 0, H-1), the
// number of rows since it arrived: age 0 is the input pixel, age a >= 1 the
// ring slot (slot(v) - a) mod 2R.  Rows before 0 clamp to row 0 and rows
// after H-1 to row H-1 (REQ-DOG-4, border replicated); the ages of a frame
// never reach a row of an earlier frame, so no reset of the ring is needed.
module dog_vpass #(
  parameter int unsigned W = 2048,
  parameter int unsigned H = 1088,
  parameter int unsigned R = 3,
  parameter int unsigned InW = 8,
  parameter int unsigned TapW = 10,
  parameter logic [TapW*(R+1)-1:0] Taps = '0,
  localparam int unsigned SumW = InW + TapW,
  localparam int unsigned ColW = $clog2(W),
  localparam int unsigned RowW = $clog2(H)
) (
  input  logic            clk_i,
  input  logic            rst_ni,
  // Input stream, raster order, at most one pixel per clock, no back-pressure
  input  logic            s_valid_i,
  input  logic [InW-1:0]  s_data_i,
  input  logic            s_sof_i,
  // Vertical sums, raster order, at most one per clock
  output logic            m_valid_o,
  output logic [SumW-1:0] m_sum_o,
  output logic [InW-1:0]  m_centre_o,
  output logic [RowW-1:0] m_row_o,
  output logic [ColW-1:0] m_col_o,
  // A frame was abandoned: s_sof_i came before its last pixel
  output logic            err_sof_o
);

  localparam int unsigned NSlots = 2 * R;
  localparam int unsigned SlotW = $clog2(NSlots);
  localparam int unsigned NTaps = 2 * R + 1;
  localparam int unsigned AgeW = $clog2(NTaps);
  localparam int unsigned VRowW = $clog2(H + R);  // virtual rows up to H-1+R
  localparam int unsigned VFirst = (H > R) ? H : R;  // first virtual row of the tail
  localparam logic [ColW-1:0] ColLast = ColW'(W - 1);
  localparam logic [RowW-1:0] RowLast = RowW'(H - 1);

  function automatic logic [SlotW-1:0] slot_add(logic [SlotW-1:0] s, int unsigned n);
    return SlotW'((int'(s) + n) % NSlots);
  endfunction

  // Age of tap u (index k = u + R) for virtual row v (REQ-DOG-4 clamp).
  function automatic logic [AgeW-1:0] tap_age(int v, int k);
    int r;
    r = v - int'(R) + (k - int'(R));
    if (r < 0) r = 0;
    if (r > int'(H) - 1) r = int'(H) - 1;
    return AgeW'(v - r);
  endfunction

  // ---- Input position -----------------------------------------------------

  logic            open_q;  // a frame started and its last pixel has not come
  logic [RowW-1:0] row_q;   // position of the open frame's next pixel
  logic [ColW-1:0] col_q;
  logic [SlotW-1:0] ptr_q;  // ring slot of the input row (advances per row)

  logic accept, in_eol, in_last, in_rd;
  logic [RowW-1:0] in_row;
  logic [ColW-1:0] in_col;

  assign accept  = s_valid_i && (s_sof_i || open_q);
  assign in_row  = s_sof_i ? '0 : row_q;
  assign in_col  = s_sof_i ? '0 : col_q;
  assign in_eol  = in_col == ColLast;
  assign in_last = in_eol && (in_row == RowLast);
  // Rows 0..R-1 only fill the ring; from row R on, each pixel completes one.
  assign in_rd   = accept && (32'(in_row) >= R);

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      open_q    <= 1'b0;
      row_q     <= '0;
      col_q     <= '0;
      ptr_q     <= '0;
      err_sof_o <= 1'b0;
    end else begin
      err_sof_o <= s_valid_i && s_sof_i && open_q;
      if (accept) begin
        open_q <= !in_last;
        col_q  <= in_eol ? '0 : in_col + 1'b1;
        row_q  <= in_last ? '0 : (in_eol ? in_row + 1'b1 : in_row);
        if (in_eol) begin
          ptr_q <= slot_add(ptr_q, 1);
        end
      end
    end
  end

  // ---- Tail: the last min(R, H) output rows -------------------------------

  logic             tail_q;
  logic [VRowW-1:0] tv_q;    // virtual row
  logic [ColW-1:0]  tcol_q;
  logic [SlotW-1:0] tptr_q;  // the slot virtual row tv_q would take

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      tail_q <= 1'b0;
      tv_q   <= '0;
      tcol_q <= '0;
      tptr_q <= '0;
    end else if (accept && in_last) begin
      tail_q <= 1'b1;
      tv_q   <= VRowW'(VFirst);
      tcol_q <= '0;
      tptr_q <= slot_add(ptr_q, 1 + VFirst - H);
    end else if (tail_q) begin
      tcol_q <= (tcol_q == ColLast) ? '0 : tcol_q + 1'b1;
      if (tcol_q == ColLast) begin
        tv_q   <= tv_q + 1'b1;
        tptr_q <= slot_add(tptr_q, 1);
        if (32'(tv_q) == H - 1 + R) begin
          tail_q <= 1'b0;
        end
      end
    end
  end

  // ---- Read: every slot at one column; the taps' sources ------------------

  logic             rd;
  logic [ColW-1:0]  rd_col;
  logic [VRowW-1:0] rd_v;
  logic [SlotW-1:0] rd_ptr;
  logic [NTaps-1:0][SlotW-1:0] rd_slot;
  logic [NTaps-1:0]            rd_zero;

  assign rd     = in_rd || tail_q;
  assign rd_col = tail_q ? tcol_q : in_col;
  assign rd_v   = tail_q ? tv_q : VRowW'(in_row);
  assign rd_ptr = tail_q ? tptr_q : ptr_q;

  always_comb begin
    for (int k = 0; k < NTaps; k++) begin
      logic [AgeW-1:0] a;
      a = tap_age(int'(rd_v), k);
      rd_zero[k] = a == '0;
      rd_slot[k] = slot_add(rd_ptr, NSlots - 32'(a));
    end
  end

  // Stage 1: the RAM read; the pixel and the write one cycle later.
  logic v1_valid_q, v1_we_q;
  logic [InW-1:0] v1_pix_q;
  logic [ColW-1:0] v1_col_q, v1_wcol_q;
  logic [RowW-1:0]  v1_row_q;
  logic [SlotW-1:0] v1_wslot_q;
  logic [NTaps-1:0][SlotW-1:0] v1_slot_q;
  logic [NTaps-1:0]            v1_zero_q;
  logic [NSlots-1:0][InW-1:0]  ring_rdata;

  dog_ring #(
    .Width (InW),
    .Depth (W),
    .NSlots(NSlots)
  ) u_ring (
    .clk_i,
    .we_i   (v1_we_q),
    .wslot_i(v1_wslot_q),
    .waddr_i(v1_wcol_q),
    .wdata_i(v1_pix_q),
    .re_i   (rd),
    .raddr_i(rd_col),
    .rdata_o(ring_rdata)
  );

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      v1_valid_q <= 1'b0;
      v1_we_q    <= 1'b0;
    end else begin
      v1_valid_q <= rd;
      v1_we_q    <= accept;
    end
  end

  always_ff @(posedge clk_i) begin
    if (accept) begin
      v1_pix_q   <= s_data_i;
      v1_wcol_q  <= in_col;
      v1_wslot_q <= ptr_q;
    end
    if (rd) begin
      v1_col_q  <= rd_col;
      v1_row_q  <= RowW'(rd_v - VRowW'(R));
      v1_slot_q <= rd_slot;
      v1_zero_q <= rd_zero;
    end
  end

  // Stage 2: the window, one row per tap.
  logic                      v2_valid_q;
  logic [NTaps-1:0][InW-1:0] v2_win_q;
  logic [ColW-1:0]           v2_col_q;
  logic [RowW-1:0]           v2_row_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      v2_valid_q <= 1'b0;
    end else begin
      v2_valid_q <= v1_valid_q;
    end
  end

  always_ff @(posedge clk_i) begin
    if (v1_valid_q) begin
      for (int k = 0; k < NTaps; k++) begin
        v2_win_q[k] <= v1_zero_q[k] ? v1_pix_q : ring_rdata[v1_slot_q[k]];
      end
      v2_col_q <= v1_col_q;
      v2_row_q <= v1_row_q;
    end
  end

  // Stages 3 to 5: the kernel; the centre and position travel beside it.
  localparam int unsigned MacLat = 3;
  logic [MacLat-1:0][InW-1:0]  d_centre_q;
  logic [MacLat-1:0][ColW-1:0] d_col_q;
  logic [MacLat-1:0][RowW-1:0] d_row_q;

  dog_mac #(
    .R   (R),
    .InW (InW),
    .TapW(TapW),
    .Taps(Taps)
  ) u_mac (
    .clk_i,
    .rst_ni,
    .valid_i(v2_valid_q),
    .win_i  (v2_win_q),
    .valid_o(m_valid_o),
    .sum_o  (m_sum_o)
  );

  always_ff @(posedge clk_i) begin
    d_centre_q <= {d_centre_q[MacLat-2:0], v2_win_q[R]};
    d_col_q    <= {d_col_q[MacLat-2:0], v2_col_q};
    d_row_q    <= {d_row_q[MacLat-2:0], v2_row_q};
  end

  assign m_centre_o = d_centre_q[MacLat-1];
  assign m_col_o    = d_col_q[MacLat-1];
  assign m_row_o    = d_row_q[MacLat-1];

  // ---- Checks ---------------------------------------------------------------

  if (R < 1 || W < 2 * R + 1 || H < 2) begin : g_bad_shape
    $fatal(1, "dog_vpass: R %0d needs W >= 2R+1 and H >= 2 (W %0d, H %0d)", R, W, H);
  end

  // verilog_format: off  (the formatter splits labelled concurrent assertions)
`ifndef SYNTHESIS
`ifndef SIFTQUAL_FI
  logic chk_on_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) chk_on_q <= 1'b0;
    else chk_on_q <= 1'b1;
  end
  // One read port: the tail runs only while the next frame is in rows 0..R-1.
  ReadOverlap_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      !(in_rd && tail_q))
    else $error("dog_vpass: input and tail read the ring in one cycle");
  // The tail of a frame ends before the next frame's last pixel.
  TailEnd_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      accept && in_last |-> !tail_q)
    else $error("dog_vpass: a frame ends while the previous tail runs");
`endif
`endif
  // verilog_format: on

endmodule
