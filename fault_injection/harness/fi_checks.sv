// Illegal-state checkers bound into the fault-injection build (simulation
// only; never part of the RTL that is synthesised).
//
// An upset can drive an FSM into an encoding its enum does not name.  The
// RTL's default branches recover from some of those, but no test ever ran
// the design there, so the campaign does not credit the recovery: the
// checker stops the simulation with $fatal and the injection is classified
// as a crash (fault_injection/README.md, "Outcome classes").
module fi_state_check #(
  parameter int unsigned Width = 3,
  parameter int unsigned States = 5  // legal encodings are 0 .. States-1
) (
  input logic             clk_i,
  input logic             rst_ni,
  input logic [Width-1:0] state_i
);
  always_ff @(posedge clk_i) begin
    if (rst_ni) begin
      assert (32'(state_i) < States)
      else $fatal(1, "illegal FSM encoding %0d in %m", state_i);
    end
  end
endmodule

// match_kp_filter's eight states fill its 3-bit encoding, and match_budget's four
// its 2 bits: an upset there lands in a legal state, so they have no checker.
bind match_engine fi_state_check #(.Width(2), .States(3)) u_fi_state (.clk_i, .rst_ni, .state_i(state_q));
bind match_tx fi_state_check #(.Width(3), .States(5)) u_fi_state (.clk_i, .rst_ni, .state_i(state_q));
bind eth_udp_tx fi_state_check #(.Width(3), .States(5)) u_fi_state (.clk_i, .rst_ni, .state_i(state_q));
bind match_top fi_state_check #(.Width(2), .States(3)) u_fi_state (.clk_i, .rst_ni, .state_i(tx_state_q));
