// Plain Verilator C++ harness of bayer_demosaic: no Python in the loop, for
// full-size frames (2048x1088 is 2.2 M pixels a frame).
//
// It replays mosaic frames at one pixel per clock or with seeded random idle
// cycles, and records every accepted input pixel's clock period and every
// output pixel with its period, so the caller checks values, flags and the
// cycle model exactly as the cocotb bench does (dut/bayer/dv/bayer_dv.py).
// Period c: the inputs set in it are taken at the rising edge that ends it;
// the outputs read in it are those after the rising edge that began it.
//
// Stimulus (little-endian): "SQBAY001", u32 seed, then ops:
//   1 FRAME u8 idle_percent u32 n, n bytes (s_sof_i with the first; before
//     each pixel, idle cycles while a draw < idle_percent) | 2 IDLE u32 cycles
//   | 0 END.
// Result: "SQBRS001", u32 W, u32 H, then records:
//   'I' u32 n, n x u32: the period of every input pixel, in order;
//   'O' u32 n, n x (u32 period, u8 R, u8 G, u8 B, u8 grey, u8 flags):
//       every output pixel, flags bit 0 sof, 1 eol, 2 eof;
//   'E' u32 n, n x u32: the periods err_sof_o was high;
//   'T' u64 total cycles; 'X' u64 reason (0 done, 1 cycle limit).

#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include "../../../dv/harness/sq_tb.h"
#include "Vbayer_demosaic.h"
#include "verilated.h"

namespace {

struct OutPixel {
  uint32_t period;
  uint8_t r, g, b, grey, flags;
};

}  // namespace

int main(int argc, char** argv) {
  sq::FrameReplay rp;
  const sq::Run run =
      sq::start(argc, argv, "demosaic stimulus", [&](const char* path, uint8_t* bad_code) {
        return sq::load_bayer_stimulus(path, &rp.seed, &rp.ops, bad_code);
      });
  FILE* out = run.out;
  auto ctx = std::make_unique<VerilatedContext>();
  auto top = std::make_unique<Vbayer_demosaic>(ctx.get());
  // Parameters are not visible as C++ constants; the harness is told them.
  const uint32_t w = SQ_W, h = SQ_H;
  // Done once nothing came out for this long after the last op (the tail
  // of a frame is two rows at one pixel per clock).
  const uint64_t quiet_limit = 4ULL * w + 64;

  top->s_valid_i = 0;
  top->s_sof_i = 0;
  top->s_data_i = 0;
  sq::reset(top.get(), 4);

  std::vector<uint32_t> in_periods, err_periods;
  std::vector<OutPixel> outs;
  uint64_t cycle = 0, quiet = 0;
  const uint64_t reason = sq::run_cycles(run.max_cycles, &cycle, [&] {
    rp.inputs(top.get());  // as the cocotb bench draws its idle cycles
    top->eval();
    if (top->m_valid_o) {
      outs.push_back(
          OutPixel{static_cast<uint32_t>(cycle), top->m_r_o, top->m_g_o, top->m_b_o, top->m_grey_o,
                   static_cast<uint8_t>(top->m_sof_o | (top->m_eol_o << 1) | (top->m_eof_o << 2))});
      quiet = 0;
    } else {
      ++quiet;
    }
    if (top->err_sof_o) err_periods.push_back(static_cast<uint32_t>(cycle));
    if (rp.send) in_periods.push_back(static_cast<uint32_t>(cycle));
    rp.clock(top.get());
    return !rp.op && quiet >= quiet_limit;
  });
  top->final();

  sq::put_head(out, "SQBRS001", w, h);
  sq::put_list(out, 'I', in_periods);
  fputc('O', out);
  sq::put32(out, static_cast<uint32_t>(outs.size()));
  for (const OutPixel& p : outs) {
    sq::put32(out, p.period);
    const uint8_t px[5] = {p.r, p.g, p.b, p.grey, p.flags};
    fwrite(px, 1, 5, out);
  }
  sq::put_list(out, 'E', err_periods);
  sq::put_end(out, cycle, reason);
  fclose(out);
  return reason == 0 ? 0 : 3;
}
