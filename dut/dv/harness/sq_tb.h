// The C++ harnesses' small library: file I/O, the stimulus formats of the
// frame harnesses, the replay pieces they share, and their command line.
//
// Users: the plain harnesses (dut/{bayer,dog,frontend,match}/dv/harness/*_tb.cpp),
// the matching core's stimulus replay (dut/match/dv/harness/sq_stimulus.h) and
// the fault-injection core (fault_injection/harness/fi_core.h).  A golden
// fault-injection run is compared cycle for cycle with a plain harness run of
// the same stimulus file, so the readers and the replay rules are one piece
// of code here, not copies that can drift apart.  Header-only: each harness
// is a single translation unit that Verilator compiles with its model.  A
// harness includes it by its path from the harness's folder; the cores that
// list the harnesses depend on siftqual:dv:tb (tb.core here), so an edit
// here changes their build-cache keys.

#ifndef SQ_TB_H_
#define SQ_TB_H_

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <utility>
#include <vector>

namespace sq {

// ---- Binary files (little-endian, as the host writes them) ------------------

inline bool read_exact(FILE* f, void* p, size_t n) { return fread(p, 1, n, f) == n; }

inline void put8(FILE* o, uint8_t v) { fwrite(&v, 1, 1, o); }
inline void put16(FILE* o, uint16_t v) { fwrite(&v, 2, 1, o); }
inline void put32(FILE* o, uint32_t v) { fwrite(&v, 4, 1, o); }
inline void put64(FILE* o, uint64_t v) { fwrite(&v, 8, 1, o); }

// The head of a frame harness's result file: magic, u32 W, u32 H.
inline void put_head(FILE* o, const char* magic, uint32_t w, uint32_t h) {
  fwrite(magic, 1, 8, o);
  put32(o, w);
  put32(o, h);
}

// A record of a result file: tag, u32 n, n x u32.
inline void put_list(FILE* o, char tag, const std::vector<uint32_t>& v) {
  fputc(tag, o);
  put32(o, static_cast<uint32_t>(v.size()));
  fwrite(v.data(), 4, v.size(), o);
}

// frontend_tb's frame record (fi_frontend_tb's FRAMES too): tag ('B' the
// receiver's, 'F' the demosaic's), u16 frame_count, block_id, flags, u64 sof,
// eof, u32 n, n pixels of bytes_per_px bytes.
inline void put_eth_frame(FILE* o, char tag, uint16_t fc, uint16_t bid, uint16_t flags,
                          uint64_t sof, uint64_t eof, const std::vector<uint8_t>& px,
                          uint32_t bytes_per_px) {
  fputc(tag, o);
  put16(o, fc);
  put16(o, bid);
  put16(o, flags);
  put64(o, sof);
  put64(o, eof);
  put32(o, static_cast<uint32_t>(px.size() / bytes_per_px));
  fwrite(px.data(), 1, px.size(), o);
}

// dog_tb's layer frame record (fi_dog_tb's FRAMES too): 'F' u8 octave, u8
// layer, u32 n, u32 first period, u32 last period, n x u16 G and, for
// layer >= 1, n x i16 D[layer-1].
inline void put_layer_frame(FILE* o, int octave, int layer, uint32_t first, uint32_t last,
                            const std::vector<uint16_t>& g, const std::vector<int16_t>& d) {
  fputc('F', o);
  put8(o, static_cast<uint8_t>(octave));
  put8(o, static_cast<uint8_t>(layer));
  put32(o, static_cast<uint32_t>(g.size()));
  put32(o, first);
  put32(o, last);
  fwrite(g.data(), 2, g.size(), o);
  if (layer > 0) fwrite(d.data(), 2, d.size(), o);
}

// The last records of every result file: 'T' u64 total cycles, 'X' u64 reason
// (0 done, 1 cycle limit).
inline void put_end(FILE* o, uint64_t total, uint64_t reason) {
  fputc('T', o);
  put64(o, total);
  fputc('X', o);
  put64(o, reason);
}

// ---- Stimulus files ---------------------------------------------------------

// Why a loader reports instead of exiting: each harness keeps its own
// messages (a plain harness names the file, a fault-injection harness
// prefixes its own name).
enum class StimulusError { kNone, kOpen, kNotStimulus, kMalformedOp };

// A stimulus file: an 8-byte magic, the u32 header words, then ops (a code
// byte and the fields read_op(f, op) reads) up to END (code 0) or the end of
// the file.  On kOpen errno is still fopen's, for perror; on kMalformedOp
// *bad_code is the code of the op that could not be read.
template <class Op, class ReadOp>
StimulusError load_ops(const char* path, const char* magic, std::initializer_list<uint32_t*> header,
                       std::vector<Op>* ops, uint8_t* bad_code, ReadOp read_op) {
  FILE* f = fopen(path, "rb");
  if (!f) return StimulusError::kOpen;
  char got[8];
  bool ok = read_exact(f, got, 8) && memcmp(got, magic, 8) == 0;
  for (uint32_t* word : header) ok = ok && read_exact(f, word, 4);
  if (!ok) {
    fclose(f);
    return StimulusError::kNotStimulus;
  }
  for (;;) {
    Op op{};
    if (!read_exact(f, &op.code, 1) || op.code == 0) break;
    if (!read_op(f, op)) {
      *bad_code = op.code;
      fclose(f);
      return StimulusError::kMalformedOp;
    }
    ops->push_back(std::move(op));
  }
  fclose(f);
  return StimulusError::kNone;
}

// A plain harness's stimulus error, then exit(2): perror for a file that does
// not open, "PATH: not a KIND file", "PATH: malformed op CODE".  A statement
// after the load's (bad_code is read by value).
inline void exit_on(StimulusError e, const char* path, const char* kind, uint8_t bad_code) {
  switch (e) {
    case StimulusError::kNone: return;
    case StimulusError::kOpen: perror(path); break;
    case StimulusError::kNotStimulus: fprintf(stderr, "%s: not a %s file\n", path, kind); break;
    case StimulusError::kMalformedOp:
      fprintf(stderr, "%s: malformed op %u\n", path, bad_code);
      break;
  }
  exit(2);
}

// The frame harnesses' ops (bayer_tb "SQBAY001", dog_tb "SQDOG001"):
// 1 FRAME u8 idle_percent u32 n (n > 0), n bytes | 2 IDLE u32 cycles |
// 3 RESET u32 cycles (the pyramid's only).
struct FrameOp {
  uint8_t code = 0;
  uint8_t idle_percent = 0;
  uint32_t arg = 0;
  std::vector<uint8_t> bytes;
};

inline bool read_frame_op(FILE* f, FrameOp& op) {
  const bool ok = read_exact(f, &op.idle_percent, 1) && read_exact(f, &op.arg, 4);
  op.bytes.resize(op.arg);
  return ok && op.arg > 0 && read_exact(f, op.bytes.data(), op.arg);
}

// A seed of 0 is xorshift's fixed point: it becomes 1.
inline StimulusError load_bayer_stimulus(const char* path, uint32_t* seed,
                                         std::vector<FrameOp>* ops, uint8_t* bad_code) {
  const StimulusError e =
      load_ops(path, "SQBAY001", {seed}, ops, bad_code, [](FILE* f, FrameOp& op) {
        if (op.code == 1) return read_frame_op(f, op);
        return op.code == 2 && read_exact(f, &op.arg, 4);
      });
  if (*seed == 0) *seed = 1;
  return e;
}

// The pyramid's IDLE and RESET ops last at least one cycle.
inline StimulusError load_dog_stimulus(const char* path, uint32_t* seed, std::vector<FrameOp>* ops,
                                       uint8_t* bad_code) {
  const StimulusError e =
      load_ops(path, "SQDOG001", {seed}, ops, bad_code, [](FILE* f, FrameOp& op) {
        if (op.code == 1) return read_frame_op(f, op);
        return (op.code == 2 || op.code == 3) && read_exact(f, &op.arg, 4) && op.arg > 0;
      });
  if (*seed == 0) *seed = 1;
  return e;
}

// The front end's ops (frontend_tb "SQETH001", u32 udp_port, u32 max_payload):
// 1 FRAME u8 mac_error u32 len, len bytes | 2 IDLE u32 cycles | 3 EOS |
// 4 RESET u32 cycles.
struct EthOp {
  uint8_t code = 0;
  uint8_t mac_error = 0;
  uint16_t addr = 0;  // a register write's address (the pipeline top's op 5)
  uint32_t arg = 0;
  std::vector<uint8_t> bytes;
};

// The fields of one EthOp of codes 1..4 after its code byte.
inline bool read_eth_op(FILE* f, EthOp& op) {
  if (op.code == 1) {
    const bool ok = read_exact(f, &op.mac_error, 1) && read_exact(f, &op.arg, 4);
    op.bytes.resize(op.arg);
    return ok && (op.arg == 0 || read_exact(f, op.bytes.data(), op.arg));
  }
  if (op.code == 2 || op.code == 4) return read_exact(f, &op.arg, 4);
  return op.code == 3;
}

inline StimulusError load_eth_stimulus(const char* path, uint32_t* port, uint32_t* max_payload,
                                       std::vector<EthOp>* ops, uint8_t* bad_code) {
  return load_ops(path, "SQETH001", {port, max_payload}, ops, bad_code, read_eth_op);
}

// ---- Replay -----------------------------------------------------------------

// xorshift32: the idle pattern is the seed's, on every machine.
inline uint32_t next_rand(uint32_t* s) {
  uint32_t x = *s;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  return *s = x;
}

// Whether a FRAME op sends its pixel `pos` this cycle: the first pixel of a
// frame comes without a draw, every other when a draw is >= idle_percent.
inline bool pixel_due(uint32_t* seed, size_t pos, uint8_t idle_percent) {
  return pos == 0 || next_rand(seed) % 100 >= idle_percent;
}

// One cycle of an op that lasts `arg` cycles (IDLE, RESET): true in its last.
inline bool wait_done(uint32_t* wait, uint32_t arg) {
  if (*wait == 0) *wait = arg;
  if (*wait <= 1) {
    *wait = 0;
    return true;
  }
  --*wait;
  return false;
}

// The replay of FrameOps into s_valid_i, s_sof_i and s_data_i (bayer_tb,
// dog_tb, fi_dog_tb): a FRAME op's pixels at one a clock or with seeded idle
// cycles, an IDLE or RESET op's cycles.  inputs() with the clock low, clock()
// for the rising edge.
struct FrameReplay {
  std::vector<FrameOp> ops;
  uint32_t seed = 1;
  size_t pc = 0, pos = 0;       // the op, and a FRAME op's next pixel
  uint32_t wait = 0;            // cycles left of an IDLE or RESET op
  const FrameOp* op = nullptr;  // this cycle's op (nullptr: every op done)
  bool send = false;            // pixel `pos` of op goes in this cycle

  template <class Top>
  void inputs(Top* top) {
    op = pc < ops.size() ? &ops[pc] : nullptr;
    top->clk_i = 0;
    top->s_valid_i = 0;
    top->s_sof_i = 0;
    send = op && op->code == 1 && pixel_due(&seed, pos, op->idle_percent);
    if (send) {
      top->s_valid_i = 1;
      top->s_sof_i = pos == 0;
      top->s_data_i = op->bytes[pos];
    }
  }

  // The rising edge, then the op advanced.
  template <class Top>
  void clock(Top* top) {
    top->clk_i = 1;
    top->eval();
    advance();
  }

 private:
  void advance() {
    if (send) {
      if (++pos == op->bytes.size()) {
        pos = 0;
        ++pc;
      }
    } else if (op && (op->code == 2 || op->code == 3)) {
      if (wait_done(&wait, op->arg)) ++pc;
    }
  }
};

// The replay of EthOps into frontend_top (frontend_tb, fi_frontend_tb): a
// FRAME op's bytes into s_t* at one a clock while s_tready_o, IDLE gaps, EOS
// strobes, RESET cycles.  inputs() with the clock low, clock() for the
// rising edge.
struct EthReplay {
  std::vector<EthOp> ops;
  size_t pc = 0, pos = 0;     // the op, and a FRAME op's next byte
  uint32_t wait = 0;          // cycles left of an IDLE or RESET op
  bool in_reset = false;      // a RESET op holds rst_ni low
  const EthOp* op = nullptr;  // this cycle's op (nullptr: every op done)
  bool drive = false;         // byte `pos` of op is offered this cycle
  bool accepted = false;      // ... and taken at the edge
  uint64_t tready_low = 0;    // cycles a byte waited for s_tready_o

  template <class Top>
  void inputs(Top* top) {
    top->clk_i = 0;
    top->s_tvalid_i = 0;
    top->s_tlast_i = 0;
    top->s_tuser_i = 0;
    top->eos_i = 0;
    top->rst_ni = 1;
    op = pc < ops.size() ? &ops[pc] : nullptr;
    drive = false;
    if (op && op->code == 1 && !op->bytes.empty()) {
      drive = true;
      top->s_tvalid_i = 1;
      top->s_tdata_i = op->bytes[pos];
      top->s_tlast_i = pos + 1 == op->bytes.size();
      top->s_tuser_i = top->s_tlast_i && op->mac_error;
    } else if (op && op->code == 3) {
      top->eos_i = 1;
    } else if (op && op->code == 4) {
      top->rst_ni = 0;
      in_reset = true;
    }
  }

  // The rising edge, then the op advanced: the receiver takes the byte
  // offered when s_tready_o is high (accepted; else tready_low counts the
  // cycle).  True when a RESET op ends (a frame it cut is not delivered).
  template <class Top>
  bool clock(Top* top) {
    accepted = drive && top->s_tready_o;
    if (drive && !top->s_tready_o) ++tready_low;
    top->clk_i = 1;
    top->eval();
    return advance();
  }

 private:
  bool advance() {
    if (accepted) {
      if (++pos == op->bytes.size()) {
        pos = 0;
        ++pc;
      }
    } else if (op && op->code == 1 && op->bytes.empty()) {
      ++pc;  // a zero-length frame has no beat
    } else if (op && (op->code == 2 || op->code == 4)) {
      if (wait_done(&wait, op->arg)) {
        ++pc;
        if (in_reset) {
          in_reset = false;
          return true;
        }
      }
    } else if (op && op->code == 3) {
      ++pc;
    }
    return false;
  }
};

// rst_ni low for `cycles` clock cycles, then high.
template <class Top>
void reset(Top* top, uint32_t cycles) {
  top->rst_ni = 0;
  for (uint32_t i = 0; i < cycles; ++i) {
    top->clk_i = 0;
    top->eval();
    top->clk_i = 1;
    top->eval();
  }
  top->rst_ni = 1;
}

// Bits [lsb, lsb+width) of a Verilator wide port (width <= 32).
inline uint32_t bits(const uint32_t* words, uint32_t lsb, uint32_t width) {
  uint64_t v = words[lsb / 32];
  if ((lsb % 32) + width > 32) v |= static_cast<uint64_t>(words[lsb / 32 + 1]) << 32;
  return static_cast<uint32_t>((v >> (lsb % 32)) & ((1ULL << width) - 1));
}

inline uint32_t clog2(uint32_t n) {
  uint32_t b = 0;
  while ((1U << b) < n) ++b;
  return b;
}

// ---- The plain harnesses' command line: STIMULUS RESULT [MAX_CYCLES] --------

struct Run {
  FILE* out;            // RESULT, open
  uint64_t max_cycles;  // the cycle limit (4e9 when not given)
};

// The usage checked, the stimulus loaded by load(path, &bad_code) (a loader
// above; its error named with `kind`, see exit_on) and the result file opened:
// each failure exits 2 with its message.
template <class Load>
Run start(int argc, char** argv, const char* kind, Load load) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s STIMULUS RESULT [MAX_CYCLES]\n", argv[0]);
    exit(2);
  }
  uint8_t bad_code = 0;
  const StimulusError error = load(argv[1], &bad_code);
  exit_on(error, argv[1], kind, bad_code);
  const uint64_t max_cycles = argc > 3 ? strtoull(argv[3], nullptr, 10) : 4000000000ULL;
  FILE* out = fopen(argv[2], "wb");
  if (!out) {
    perror(argv[2]);
    exit(2);
  }
  return {out, max_cycles};
}

// The clock loop: one() with *cycle = 0, 1, ... until it returns true (done:
// reason 0) or *cycle reaches max_cycles (reason 1).
template <class OneCycle>
uint64_t run_cycles(uint64_t max_cycles, uint64_t* cycle, OneCycle one) {
  for (;; ++*cycle) {
    if (*cycle >= max_cycles) return 1;
    if (one()) return 0;
  }
}

}  // namespace sq

#endif  // SQ_TB_H_
