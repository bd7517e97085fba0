// Both dividers side by side on one start: sift_div at NumW 20, DenW 12, QW 8
// (saturation reachable) and sift_div_round at AW 16, BW 12, QW 6.
module sift_div_tb (
  input  logic               clk_i,
  input  logic               rst_ni,
  input  logic               start_i,
  input  logic [19:0]        num_i,
  input  logic [11:0]        den_i,
  input  logic signed [15:0] a_i,
  input  logic signed [11:0] b_i,
  output logic               busy_o,
  output logic               done_o,
  output logic [7:0]         quot_o,
  output logic               r_busy_o,
  output logic               r_done_o,
  output logic signed [5:0]  q_o
);
  sift_div #(.NumW(20), .DenW(12), .QW(8)) u_div (
    .clk_i, .rst_ni, .start_i, .num_i, .den_i, .busy_o, .done_o, .quot_o
  );
  sift_div_round #(.AW(16), .BW(12), .QW(6)) u_round (
    .clk_i, .rst_ni, .start_i, .a_i, .b_i, .busy_o(r_busy_o), .done_o(r_done_o), .q_o
  );
endmodule
