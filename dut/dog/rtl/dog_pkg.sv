// Constants of the Gaussian and DoG pyramid, dut/SPEC.md REQ-DOG-1..4.
//
// The kernels are stored as half kernels, centre tap first: tap u of a
// kernel of radius R is bits [10*u +: 10] of its vector (the kernels are
// symmetric, REQ-DOG-3, so taps -u and u are one value).  The same numbers
// are siftqual/model/constants.py's K_INIT and K_LAYER; dut/dog/dv/test_dog_pkg.py
// checks the two against each other.
package dog_pkg;

  localparam int unsigned NOct = 4;  // REQ-DOG-1
  localparam int unsigned NGauss = 6;  // G[k][0..5]
  localparam int unsigned NDog = 5;  // D[k][0..4]
  localparam int unsigned GW = 12;  // U8.4 Gaussian values (REQ-DOG-2)
  localparam int unsigned DW = 13;  // signed DoG values
  localparam int unsigned TapW = 10;  // taps sum to 1024 (REQ-DOG-3)
  localparam int unsigned MaxR = 6;

  // Radii of K_init and K_1..K_5.
  localparam int unsigned RInit = 3;
  localparam int unsigned RLayer[1:5] = '{2, 3, 4, 5, 6};

  // Half kernels, centre first (tap 0 in the low bits).
  localparam logic [TapW*(MaxR+1)-1:0] KInit = {
    10'd0, 10'd0, 10'd0, 10'd1, 10'd33, 10'd242, 10'd472
  };
  localparam logic [TapW*(MaxR+1)-1:0] KLayer[1:5] = '{
      {10'd0, 10'd0, 10'd0, 10'd0, 10'd18, 10'd228, 10'd532},
      {10'd0, 10'd0, 10'd0, 10'd3, 10'd50, 10'd248, 10'd422},
      {10'd0, 10'd0, 10'd2, 10'd16, 10'd87, 10'd240, 10'd334},
      {10'd0, 10'd1, 10'd9, 10'd39, 10'd114, 10'd215, 10'd268},
      {10'd2, 10'd7, 10'd25, 10'd63, 10'd124, 10'd185, 10'd212}
  };

  // REQ-DOG-4: the final shift of a blur, 8-bit input to U8.4 (2^20 / 2^4)
  // and U8.4 to U8.4.
  localparam int unsigned ShiftInit = 16;
  localparam int unsigned ShiftLayer = 20;

endpackage
