// Plain Verilator C++ harness of the whole pipeline (siftqual_top_dv around
// siftqual_top): no Python in the loop.
//
// It writes the configuration registers, replays Ethernet frames into the
// receiver at one byte per clock (honouring s_tready_o), with idle gaps,
// end-of-stream strobes and resets, applies seeded back-pressure to the
// output stream, and writes the output Ethernet frames, the keypoint
// stream, each front-end frame (its RGB and grey pixels, or only its
// cycles), a dump of every register window and the cycle figures.
// `siftqual sim CAPTURE.pcap` and `make bench` drive it.
//
// Stimulus (little-endian): "SQTOP001", u32 seed, u32 stall_percent (of
// output cycles with m_tready_i low), u32 pixels (1: write each frame's
// pixels), then ops: 1 FRAME u8 mac_error u32 len, len bytes | 2 IDLE u32
// cycles | 3 EOS | 4 RESET u32 cycles | 5 REG_WRITE u16 addr u32 value |
// 0 END.
// Result: "SQTOP001", u32 W, u32 H, then records:
//   'F' u16 frame_count u16 block_id u16 flags u64 sof u64 eof u32 n, n x 4
//       bytes R G B grey (a front-end frame; n = 0 without pixels);
//   'K' u8 kind u16 score u64 cycle, 225 bytes (a keypoint-stream beat, the
//       1800-bit data most significant byte first);
//   'P' u64 cycle u32 len, len bytes (an output Ethernet frame, its last byte's cycle);
//   'R' u16 addr u32 value (the register dump at the end: windows 0, 1, 4, 6);
//   'Z' u64 cycle (a RESET op ended: what follows is the pipeline's after reset);
//   'Q' u64 cycles s_tready_o was low while a byte waited;
//   'T' u64 total cycles; 'X' u64 reason (0 done, 1 cycle limit).

#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include "../../../dv/harness/sq_tb.h"
#include "Vsiftqual_top_dv.h"
#include "verilated.h"

namespace {

constexpr int kRecordBytes = 225;
constexpr uint8_t kRegWrite = 5;
// The windows the register port decodes (dut/regs/siftqual_regs.md).
constexpr uint16_t kWindows[] = {0x000, 0x100, 0x400, 0x600};

struct Capture {
  bool open = false;
  uint64_t sof = 0;
  std::vector<uint8_t> px;
};

bool read_top_op(FILE* f, sq::EthOp& op) {
  if (op.code == kRegWrite) return sq::read_exact(f, &op.addr, 2) && sq::read_exact(f, &op.arg, 4);
  return sq::read_eth_op(f, op);
}

}  // namespace

int main(int argc, char** argv) {
  sq::EthReplay rp;
  uint32_t seed = 0, stall = 0, pixels = 0;
  const sq::Run run =
      sq::start(argc, argv, "pipeline stimulus", [&](const char* path, uint8_t* bad_code) {
        const auto e = sq::load_ops(path, "SQTOP001", {&seed, &stall, &pixels}, &rp.ops, bad_code,
                                    read_top_op);
        if (seed == 0) seed = 1;
        return e;
      });
  FILE* out = run.out;
  auto ctx = std::make_unique<VerilatedContext>();
  auto top = std::make_unique<Vsiftqual_top_dv>(ctx.get());
  const uint32_t w = SQ_W, h = SQ_H;
  sq::put_head(out, "SQTOP001", w, h);
  constexpr uint64_t kQuiet = 64;  // busy_o low this long after the last op: done

  top->m_tready_i = 1;
  top->reg_we_i = 0;
  sq::reset(top.get(), 4);

  Capture cap;
  uint64_t cycle = 0, quiet = 0;
  std::vector<uint8_t> frame;
  const uint64_t reason = sq::run_cycles(run.max_cycles, &cycle, [&] {
    const sq::EthOp* op = rp.pc < rp.ops.size() ? &rp.ops[rp.pc] : nullptr;
    const bool reg = op && op->code == kRegWrite;
    if (reg) {  // a register write takes its own cycle, no Ethernet byte beside it
      top->clk_i = 0;
      top->s_tvalid_i = 0;
      top->s_tlast_i = 0;
      top->s_tuser_i = 0;
      top->eos_i = 0;
      top->rst_ni = 1;
      top->reg_we_i = 1;
      top->reg_addr_i = op->addr;
      top->reg_wdata_i = op->arg;
    } else {
      top->reg_we_i = 0;
      rp.inputs(top.get());
    }
    top->m_tready_i = !(stall && sq::next_rand(&seed) % 100 < stall);
    top->eval();
    // Outputs of this cycle (what the next stage takes at the rising edge).
    const bool in_reset = !top->rst_ni;
    if (top->rgb_valid_o && !in_reset) {
      if (top->rgb_sof_o) cap = Capture{true, cycle, {}};
      if (cap.open && pixels) {
        cap.px.push_back(top->rgb_r_o);
        cap.px.push_back(top->rgb_g_o);
        cap.px.push_back(top->rgb_b_o);
        cap.px.push_back(top->grey_o);
      }
      if (top->rgb_eof_o && cap.open) {
        sq::put_eth_frame(out, 'F', top->frame_count_o, top->block_id_o, top->flags_o, cap.sof,
                          cycle, cap.px, 4);
        cap.open = false;
      }
    }
    if (top->kp_fire_o && !in_reset) {
      fputc('K', out);
      sq::put8(out, top->kp_kind_o);
      sq::put16(out, top->kp_score_o);
      sq::put64(out, cycle);
      for (int i = 0; i < kRecordBytes; ++i)
        sq::put8(out, static_cast<uint8_t>(sq::bits(top->kp_data_o.data(), 1792 - 8 * i, 8)));
    }
    if (top->m_tvalid_o && top->m_tready_i && !in_reset) {
      frame.push_back(top->m_tdata_o);
      if (top->m_tlast_o) {
        fputc('P', out);
        sq::put64(out, cycle);
        sq::put32(out, static_cast<uint32_t>(frame.size()));
        fwrite(frame.data(), 1, frame.size(), out);
        frame.clear();
      }
    }
    if (reg) {
      top->clk_i = 1;
      top->eval();
      ++rp.pc;
    } else if (rp.clock(top.get())) {  // cut by reset: neither frame is delivered
      cap.open = false;
      frame.clear();
      fputc('Z', out);
      sq::put64(out, cycle);
    }
    quiet = top->busy_o ? 0 : quiet + 1;
    return rp.pc >= rp.ops.size() && quiet >= kQuiet;
  });
  // The register dump: the data of an address come the cycle after it.
  top->reg_we_i = 0;
  for (const uint16_t base : kWindows) {
    for (uint16_t off = 0; off < 0x100; off += 4) {
      top->reg_addr_i = base + off;
      top->clk_i = 0;
      top->eval();
      top->clk_i = 1;
      top->eval();
      fputc('R', out);
      sq::put16(out, static_cast<uint16_t>(base + off));
      sq::put32(out, top->reg_rdata_o);
    }
  }
  fputc('Q', out);
  sq::put64(out, rp.tready_low);
  sq::put_end(out, cycle, reason);
  fclose(out);
  top->final();
  return reason ? 3 : 0;
}
