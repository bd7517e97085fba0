// Plain Verilator C++ harness of frontend_top: no Python in the loop.
//
// It replays a binary stimulus of Ethernet frames into the receiver at one
// byte per clock (honouring s_tready_o, as a MAC's FIFO would), with idle
// gaps, end-of-stream strobes and resets, and writes every frame the
// receiver and the demosaic deliver, the receiver's counters and the cycle
// figures to a binary result file.  `siftqual sim CAPTURE.pcap` and
// `make bench` drive it.
//
// Stimulus (little-endian): "SQETH001", u32 udp_port, u32 max_payload,
// then ops: 1 FRAME u8 mac_error u32 len, len bytes | 2 IDLE u32 cycles |
// 3 EOS | 4 RESET u32 cycles | 0 END.
// Result: "SQFRE001", u32 W, u32 H, then records:
//   'B' u16 frame_count u16 block_id u16 flags u64 sof u64 eof u32 n, n bytes
//       (a receiver frame: mosaic bytes from its first to its last pixel);
//   'F' the same header, u32 n, n x 4 bytes R G B grey (a demosaic frame);
//   'C' 18 x u32 (the REQ-RX counters, RxCounters order);
//   'Q' u64 cycles s_tready_o was low while a frame waited;
//   'T' u64 total cycles; 'X' u64 reason (0 done, 1 cycle limit).
// A frame whose pixel count is not W*H is still written, with its count,
// so the caller names it; metadata is taken with the last pixel.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include "../../../dv/harness/sq_tb.h"
#include "Vfrontend_top.h"
#include "verilated.h"

namespace {

struct Capture {
  bool open = false;
  uint64_t sof = 0;
  std::vector<uint8_t> px;
};

}  // namespace

int main(int argc, char** argv) {
  sq::EthReplay rp;
  uint32_t port = 0, max_payload = 0;
  const sq::Run run =
      sq::start(argc, argv, "front-end stimulus", [&](const char* path, uint8_t* bad_code) {
        return sq::load_eth_stimulus(path, &port, &max_payload, &rp.ops, bad_code);
      });
  FILE* out = run.out;
  auto ctx = std::make_unique<VerilatedContext>();
  auto top = std::make_unique<Vfrontend_top>(ctx.get());
  // Parameters are not visible as C++ constants; the harness is told them.
  const uint32_t w = SQ_W, h = SQ_H;
  sq::put_head(out, "SQFRE001", w, h);
  // Quiet after the last op: nothing left inside once neither stream has
  // moved for this long (the demosaic's tail is a few rows at one per clock).
  const uint64_t quiet_limit = 8ULL * w + 256;

  top->cfg_udp_port_i = port;
  top->cfg_max_payload_i = max_payload;
  sq::reset(top.get(), 4);

  Capture rx_cap, dm_cap;
  uint64_t cycle = 0, quiet = 0;
  const uint64_t reason = sq::run_cycles(run.max_cycles, &cycle, [&] {
    rp.inputs(top.get());  // the inputs of this cycle
    top->eval();
    // Outputs of this cycle (what the next stage takes at the rising edge).
    bool moved = false;
    if (top->bayer_valid_o) {
      moved = true;
      if (top->bayer_sof_o) rx_cap = Capture{true, cycle, {}};
      if (rx_cap.open) rx_cap.px.push_back(top->bayer_data_o);
    }
    if (top->m_valid_o) {
      moved = true;
      if (top->m_sof_o) dm_cap = Capture{true, cycle, {}};
      if (dm_cap.open) {
        dm_cap.px.push_back(top->m_r_o);
        dm_cap.px.push_back(top->m_g_o);
        dm_cap.px.push_back(top->m_b_o);
        dm_cap.px.push_back(top->m_grey_o);
      }
    }
    // The receiver's metadata is its own output at its last pixel; the
    // demosaic's comes from the top's queue with its last pixel.
    if (top->bayer_valid_o && top->bayer_eof_o && rx_cap.open) {
      sq::put_eth_frame(out, 'B', top->bayer_frame_count_o, top->bayer_block_id_o,
                        top->bayer_flags_o, rx_cap.sof, cycle, rx_cap.px, 1);
      rx_cap.open = false;
    }
    if (top->m_valid_o && top->m_eof_o && dm_cap.open) {
      sq::put_eth_frame(out, 'F', top->m_frame_count_o, top->m_block_id_o, top->m_flags_o,
                        dm_cap.sof, cycle, dm_cap.px, 4);
      dm_cap.open = false;
    }
    if (rp.clock(top.get())) rx_cap.open = dm_cap.open = false;  // cut by reset: not delivered
    moved |= rp.accepted;
    quiet = moved ? 0 : quiet + 1;
    return rp.pc >= rp.ops.size() && quiet >= quiet_limit;
  });
  fputc('C', out);
  for (int i = 0; i < 18; ++i) sq::put32(out, top->rx_cnt_o[i]);
  fputc('Q', out);
  sq::put64(out, rp.tready_low);
  sq::put_end(out, cycle, reason);
  fclose(out);
  top->final();
  return reason ? 3 : 0;
}
