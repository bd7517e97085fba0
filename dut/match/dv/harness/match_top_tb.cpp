// Plain Verilator C++ harness of match_top: no Python in the loop.
//
// It replays a binary stimulus file (register writes, keypoint-stream beats,
// idle gaps, resets) at full rate, applies output backpressure from a seeded
// generator, and writes every output Ethernet frame, the cycle stamps of each
// frame and a register dump to a binary result file.  `siftqual sim` and
// `make bench` drive it; the pyuvm environment measures itself against it.
//
// Stimulus file (little-endian): "SQSTIM02", u32 seed, u32 stall_percent,
// then ops: 1 REG_WRITE u8 addr u32 data | 2 BEAT u8 kind, u16 score (the
// kp_score_i of a KP), 225 bytes (the 1800-bit kp_data word, most
// significant byte first) | 3 IDLE u32 cycles |
// 4 RESET u32 cycles | 0 END.
// Result file: "SQRES001", then records: 'P' u32 len, bytes (an Ethernet
// frame) | 'S' u64 cycle (a SOF accepted) | 'E' u64 cycle (a FRAME_END
// packet's last byte accepted) | 'R' u8 addr u32 value (register dump at the
// end, 0x00..0x7C, REQ-REG-1) | 'T' u64 total cycles | 'X' u64 reason (0 done, 1 timeout).
// The stimulus reader, the backpressure generator and the record packing
// are in sq_stimulus.h, shared with fault_injection/harness/fi_tb.cpp.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include "Vmatch_top.h"
#include "sq_stimulus.h"
#include "verilated.h"

namespace {

using sq::kStatusAddr;
constexpr uint64_t kQuietCycles =
    64;  // STATUS idle and the output idle this long: the core is done

}  // namespace

int main(int argc, char** argv) {
  uint32_t seed = 0, stall = 0;
  std::vector<sq::Op> ops;
  const sq::Run run = sq::start(argc, argv, "stimulus", [&](const char* path, uint8_t* bad_code) {
    return sq::load_stimulus(path, &ops, &seed, &stall, bad_code);
  });
  FILE* out = run.out;
  fwrite("SQRES001", 1, 8, out);

  auto ctx = std::make_unique<VerilatedContext>();
  auto top = std::make_unique<Vmatch_top>(ctx.get());
  sq::Rng rng = sq::stall_rng(seed);

  std::vector<uint8_t> frame;
  uint64_t cycle = 0, quiet = 0;
  size_t pc = 0;
  uint32_t wait = 0;  // cycles left of an IDLE or RESET op
  bool in_reset = false, beat_pending = false;

  auto put_u64 = [&](char tag, uint64_t v) {
    fputc(tag, out);
    fwrite(&v, 8, 1, out);
  };

  top->clk_i = 0;
  top->rst_ni = 0;
  top->eval();
  top->rst_ni = 1;
  top->eval();

  uint8_t reason = 0;
  for (;;) {
    // Inputs for this cycle, set while the clock is low.
    sq::drive_inputs(top.get(), ops, rng, stall, pc, wait, in_reset, beat_pending);
    top->eval();
    const bool kp_fire = top->kp_valid_i && top->kp_ready_o && !in_reset;
    const bool eth_fire = top->eth_tvalid_o && top->eth_tready_i && !in_reset;
    const uint8_t byte = top->eth_tdata_o;
    const bool last = top->eth_tlast_o;
    const uint8_t kind = top->kp_kind_i;

    top->clk_i = 1;
    top->eval();
    ++cycle;

    if (in_reset) frame.clear();
    if (kp_fire) {
      beat_pending = false;
      ++pc;
      if (kind == 1) put_u64('S', cycle);
    }
    if (eth_fire) {
      frame.push_back(byte);
      quiet = 0;
      if (last) {
        uint32_t n = static_cast<uint32_t>(frame.size());
        fputc('P', out);
        fwrite(&n, 4, 1, out);
        fwrite(frame.data(), 1, n, out);
        // SQ type byte: Ethernet 14 + IPv4 20 + UDP 8 + 3.
        if (n > 45 && frame[45] == 3) put_u64('E', cycle);
        frame.clear();
      }
    } else {
      ++quiet;
    }
    if (wait > 0 && --wait == 0) in_reset = false;
    const bool core_idle = top->reg_addr_i == kStatusAddr && (top->reg_rdata_o & 0x5u) == 0;
    if (pc >= ops.size() && !beat_pending && wait == 0 && quiet >= kQuietCycles && core_idle) break;
    if (cycle >= run.max_cycles) {
      reason = 1;
      break;
    }
  }

  // Register dump through the register port (one-cycle read latency).
  top->kp_valid_i = 0;
  for (uint32_t addr = 0; addr <= 0x7C; addr += 4) {
    top->clk_i = 0;
    top->reg_addr_i = addr;
    top->eval();
    top->clk_i = 1;
    top->eval();
    fputc('R', out);
    fputc(static_cast<int>(addr), out);
    uint32_t v = top->reg_rdata_o;
    fwrite(&v, 4, 1, out);
  }
  sq::put_end(out, cycle, reason);
  fclose(out);
  top->final();
  return reason == 0 ? 0 : 3;
}
