// Synchronous FIFO, first-word fall-through, storage in one inferable RAM
// (a plain array written and read in one always_ff, no reset on it).
//
// The read port's register is the head: whenever it is empty or being
// popped and the RAM holds a word, the next word is read, so rdata_o and
// valid_o show the oldest entry without a request.  A push while full and a
// pop while empty are ignored.  match_fifo (dut/match) has the same cycle
// behaviour with TMR and ECC variants; the two are to become one primitive
// when the keypoint core is hardened.
module sift_fifo #(
  parameter int unsigned Width = 32,
  parameter int unsigned Depth = 16,
  localparam int unsigned PtrW = $clog2(Depth),
  localparam int unsigned CntW = $clog2(Depth + 1)
) (
  input  logic             clk_i,
  input  logic             rst_ni,
  input  logic             push_i,
  input  logic [Width-1:0] wdata_i,
  output logic             full_o,
  input  logic             pop_i,
  output logic [Width-1:0] rdata_o,
  output logic             valid_o,
  output logic [CntW-1:0]  count_o   // words held, the head included
);

  (* no_rw_check *)
  logic [Width-1:0] mem[Depth];
  logic [PtrW-1:0] wptr_q, rptr_q;
  logic [CntW-1:0]  stored_q;  // words in the RAM, the head excluded
  logic             head_q;

  logic push, pop, load;
  assign push = push_i && !full_o;
  assign pop  = pop_i && head_q;
  // Refill the head from the RAM when it is empty or leaving.
  assign load = (stored_q != '0) && (!head_q || pop);

  always_ff @(posedge clk_i) begin
    if (push) mem[wptr_q] <= wdata_i;
    if (load) rdata_o <= mem[rptr_q];
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      wptr_q   <= '0;
      rptr_q   <= '0;
      stored_q <= '0;
      head_q   <= 1'b0;
    end else begin
      if (push) wptr_q <= (wptr_q == PtrW'(Depth - 1)) ? '0 : wptr_q + 1'b1;
      if (load) rptr_q <= (rptr_q == PtrW'(Depth - 1)) ? '0 : rptr_q + 1'b1;
      stored_q <= stored_q + CntW'(push) - CntW'(load);
      if (load) head_q <= 1'b1;
      else if (pop) head_q <= 1'b0;
    end
  end

  // A word pushed into an empty FIFO is in the RAM for one cycle before it
  // reaches the head; it counts from the cycle after the push.
  assign count_o = stored_q + CntW'(head_q);
  assign full_o  = stored_q == CntW'(Depth);
  assign valid_o = head_q;

  if (Depth < 2) begin : g_bad_depth
    $fatal(1, "sift_fifo: Depth %0d < 2", Depth);
  end

endmodule
