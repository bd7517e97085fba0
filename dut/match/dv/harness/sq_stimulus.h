// Stimulus replay shared by the two C++ harnesses of match_top:
// dut/match/dv/harness/match_top_tb.cpp (`siftqual sim`, `make bench`) and
// fault_injection/harness/fi_tb.cpp (fault-injection campaigns).
//
// Why one header: a fault-injection golden run is compared, cycle for cycle,
// with a harness run of the same stimulus file, so the file reader, the
// output backpressure generator and the packing of a record into kp_data_i
// must be one piece of code, not two copies that can drift apart.  Why
// inline functions in a header: each harness is a single translation unit
// that Verilator compiles together with its model, with no library between
// them.  Both builders (siftqual/harness.py, fault_injection/simulator.py)
// add this folder to the compiler's include path (-CFLAGS -I) and hash this
// file into their build cache key, so an edit here rebuilds both.
//
// The stimulus file format is documented at the top of match_top_tb.cpp; its
// reader is sq_tb.h's (dut/dv/harness), the frame harnesses' too.

#ifndef SQ_STIMULUS_H_
#define SQ_STIMULUS_H_

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "../../../dv/harness/sq_tb.h"
#include "Vmatch_top.h"

namespace sq {

// REQ-REG-1 STATUS: bit 0 frame open, bit 2 transmitting.
constexpr uint32_t kStatusAddr = 0x68;

// One REQ-REC-1 record: the 1800-bit kp_data word, most significant byte first.
constexpr int kRecordBytes = 225;

// One stimulus op: 1 REG_WRITE (addr, value) | 2 BEAT (kind, score in value,
// data) | 3 IDLE (cycles in value) | 4 RESET (cycles in value).
struct Op {
  uint8_t code;
  uint8_t kind_or_addr;
  uint32_t value;
  uint8_t data[kRecordBytes];
};

// Reads the header into *seed and *stall and every op up to END (or the end
// of the file) into *ops (sq_tb.h's load_ops: errno, *bad_code).
inline StimulusError load_stimulus(const char* path, std::vector<Op>* ops, uint32_t* seed,
                                   uint32_t* stall, uint8_t* bad_code) {
  return load_ops(path, "SQSTIM02", {seed, stall}, ops, bad_code, [](FILE* f, Op& op) {
    switch (op.code) {
      case 1: return read_exact(f, &op.kind_or_addr, 1) && read_exact(f, &op.value, 4);
      case 2: {
        uint16_t score = 0;
        const bool ok = read_exact(f, &op.kind_or_addr, 1) && read_exact(f, &score, 2) &&
                        read_exact(f, op.data, kRecordBytes);
        op.value = score;
        return ok;
      }
      case 3:
      case 4: return read_exact(f, &op.value, 4);
      default: return false;
    }
  });
}

// xorshift64*: a fixed, portable stall pattern for a given seed.  Its state
// is part of fi_tb's state hash, so both harnesses must advance it alike.
struct Rng {
  uint64_t s;
  uint32_t next() {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return static_cast<uint32_t>((s * 2685821657736338717ULL) >> 32);
  }
};

// The generator for a stimulus file's seed.
inline Rng stall_rng(uint32_t seed) { return Rng{seed * 0x9E3779B97F4A7C15ULL + 1}; }

// eth_tready_i for one cycle: low in about stall_percent % of the cycles.
// With no stall the generator is not advanced at all.
inline bool output_ready(Rng& rng, uint32_t stall_percent) {
  return stall_percent == 0 || (rng.next() % 100) >= stall_percent;
}

// Big-endian record bytes into Verilator's 32-bit words (word 0 = bits 31..0).
inline void set_data(Vmatch_top* top, const uint8_t* bytes) {
  for (int w = 0; w < (1800 + 31) / 32; ++w) top->kp_data_i[w] = 0;
  for (int k = 0; k < kRecordBytes; ++k) {
    const int bit = (kRecordBytes - 1 - k) * 8;
    top->kp_data_i[bit / 32] |= static_cast<uint32_t>(bytes[k]) << (bit % 32);
  }
}

// The inputs of one cycle, set while the clock is low: the register port
// idles on STATUS (polled: rdata is STATUS from the previous cycle on, the
// harnesses' completion rule reads it), eth_tready_i from the generator, and
// the next op once the previous one is done (an IDLE or RESET op has no
// cycles left of `wait`, a beat has been accepted: beat_pending clear).  A
// register write and the IDLE/RESET ops advance `pc` here; a beat advances it
// when the core accepts it, which is the caller's to see after eval().
inline void drive_inputs(Vmatch_top* top, const std::vector<Op>& ops, Rng& rng,
                         uint32_t stall_percent, size_t& pc, uint32_t& wait, bool& in_reset,
                         bool& beat_pending) {
  top->clk_i = 0;
  top->reg_we_i = 0;
  top->reg_addr_i = kStatusAddr;
  top->eth_tready_i = output_ready(rng, stall_percent);
  if (wait == 0 && !beat_pending && pc < ops.size()) {
    const Op& op = ops[pc];
    switch (op.code) {
      case 1:
        top->reg_we_i = 1;
        top->reg_addr_i = op.kind_or_addr;
        top->reg_wdata_i = op.value;
        ++pc;
        break;
      case 2:
        top->kp_kind_i = op.kind_or_addr;
        top->kp_score_i = op.value;
        set_data(top, op.data);
        beat_pending = true;
        break;
      case 3:
        wait = op.value;
        ++pc;
        break;
      case 4:
        wait = op.value;
        in_reset = true;
        ++pc;
        break;
    }
  }
  top->kp_valid_i = beat_pending;
  top->rst_ni = !in_reset;
}

}  // namespace sq

#endif  // SQ_STIMULUS_H_
