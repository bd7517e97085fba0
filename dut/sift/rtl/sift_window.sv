// The window ring of one detection layer G[k][i]: NR rows of the layer, one
// block RAM each (dog_ring), a row per slot taken in turn across frames, and
// the bookkeeping that tells the copier where a keypoint's rows are, whether
// they have all arrived and whether one has been overwritten
// (dut/sift/README.md, "The keypoint core").
//
// Slots advance at every row start, whatever the frame, so the rows of one
// frame's end and the next frame's start never share a slot until NR rows
// later.  Each frame start (row 0, column 0) records its slot and its
// absolute row count under the frame's 2-bit id, the count of frame starts
// since reset; a keypoint names its frame by that id.
module sift_window #(
  parameter int unsigned Wk = 2048,
  parameter int unsigned Hk = 1088,
  parameter int unsigned NR = 44,
  localparam int unsigned ColW = $clog2(Wk),
  localparam int unsigned RowW = $clog2(Hk),
  localparam int unsigned SlotW = $clog2(NR),
  localparam int unsigned AbsW = 16
) (
  input  logic                      clk_i,
  input  logic                      rst_ni,
  // the layer's stream (dog_pyramid)
  input  logic                      s_valid_i,
  input  logic [11:0]               s_data_i,
  input  logic [RowW-1:0]           s_row_i,
  input  logic [ColW-1:0]           s_col_i,
  // a keypoint's window: patch row 0 is octave row q_row_i - 18 of frame q_frm_i
  input  logic [1:0]                q_frm_i,
  input  logic [RowW-1:0]           q_row_i,
  input  logic [4:0]                q_margin_i,  // M_i: rows r - M_i .. r + M_i are used
  output logic                      q_complete_o,
  output logic                      q_lost_o,
  output logic [SlotW-1:0]          q_base_o,    // slot of patch row 0
  // column reads of every slot
  input  logic                      re_i,
  input  logic [ColW-1:0]           raddr_i,
  output logic [NR-1:0][11:0]       rdata_o
);

  localparam int unsigned Half = 18;  // patch rows above the keypoint (R = 17 plus the gradient)

  logic [SlotW-1:0] slot_q;              // slot of the row being written
  logic [AbsW-1:0]  abs_q;               // rows started since reset, mod 2^AbsW
  logic [1:0]       frm_q;               // id of the frame being written
  logic [RowW-1:0]  done_row_q;          // last row of frame frm_q written to its end
  logic             done_any_q;          // some row of frame frm_q is complete
  logic [3:0][SlotW-1:0] base_slot_q;    // slot of row 0, per frame id
  logic [3:0][AbsW-1:0]  base_abs_q;     // abs_q at row 0, per frame id

  logic row_start, frame_start, row_end;
  assign row_start   = s_valid_i && s_col_i == '0;
  assign frame_start = row_start && s_row_i == '0;
  assign row_end     = s_valid_i && s_col_i == ColW'(Wk - 1);

  logic [SlotW-1:0] slot_next;
  assign slot_next = (slot_q == SlotW'(NR - 1)) ? '0 : slot_q + 1'b1;
  logic [1:0] frm_next;
  assign frm_next = frm_q + 1'b1;

  // The slot the current value goes to: the next one at a row start.
  logic [SlotW-1:0] wslot;
  assign wslot = row_start ? slot_next : slot_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      slot_q      <= SlotW'(NR - 1);
      abs_q       <= '1;
      frm_q       <= 2'd3;   // the first frame start takes id 0
      done_row_q  <= '0;
      done_any_q  <= 1'b0;
      base_slot_q <= '0;
      base_abs_q  <= '0;
    end else begin
      if (row_start) begin
        slot_q <= slot_next;
        abs_q  <= abs_q + 1'b1;
      end
      if (frame_start) begin
        frm_q                 <= frm_next;
        base_slot_q[frm_next] <= slot_next;
        base_abs_q[frm_next]  <= abs_q + 1'b1;
        done_any_q            <= 1'b0;
      end
      if (row_end) begin
        done_row_q <= s_row_i;
        done_any_q <= 1'b1;
      end
    end
  end

  dog_ring #(
    .Width (12),
    .Depth (Wk),
    .NSlots(NR)
  ) u_ring (
    .clk_i,
    .we_i   (s_valid_i),
    .wslot_i(wslot),
    .waddr_i(s_col_i),
    .wdata_i(s_data_i),
    .re_i,
    .raddr_i,
    .rdata_o
  );

  // ---- a keypoint's window ----
  // Patch row 0 is octave row r - 18, which may lie above the frame for
  // layers 1 and 2 (r >= 12): those rows are never read, so its slot is
  // taken modulo NR like any other.
  localparam int unsigned OffW = RowW + 2;
  logic [SlotW-1:0] top_off;  // (r - 18) mod NR, from r + NR - 18 >= 0
  assign top_off = SlotW'((OffW'(q_row_i) + OffW'(NR - Half)) % OffW'(NR));
  logic [SlotW:0] base_sum;
  assign base_sum = (SlotW + 1)'(base_slot_q[q_frm_i]) + (SlotW + 1)'(top_off);
  assign q_base_o = (base_sum >= (SlotW + 1)'(NR)) ? SlotW'(base_sum - (SlotW + 1)'(NR))
                                                    : SlotW'(base_sum);

  // Complete: row r + M_i of the keypoint's frame is written (or the ring
  // has moved on to a later frame: every row of this one is).
  assign q_complete_o = (frm_q != q_frm_i)
                     || (done_any_q
                         && {1'b0, done_row_q} >= (RowW + 1)'(q_row_i) + (RowW + 1)'(q_margin_i));

  // Lost: the slot of row r - M_i has been taken again, that is the row now
  // written is NR or more rows after it.
  logic [AbsW-1:0] first_used;  // absolute row of r - M_i
  assign first_used = base_abs_q[q_frm_i] + AbsW'(q_row_i) - AbsW'(q_margin_i);
  logic [AbsW-1:0] age;
  assign age = abs_q - first_used;
  assign q_lost_o = !age[AbsW-1] && age >= AbsW'(NR);

  if (NR < 2 * Half + 2) begin : g_bad_nr
    $fatal(1, "sift_window: NR %0d < 38: a window needs 37 rows and one being written", NR);
  end

endmodule
