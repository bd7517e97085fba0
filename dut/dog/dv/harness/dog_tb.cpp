// Plain Verilator C++ harness of dog_pyramid: no Python in the loop, for
// full-size frames (2048x1088 gives 24 layer streams of 3 M values a frame).
//
// It replays grey frames at one pixel per clock or with seeded random idle
// cycles, with idle gaps and resets between or inside them, and assembles
// every layer stream into frames: a stream's frame starts at its (0, 0) and
// takes the values in raster order; a value at any other position than the
// next one is an order error, recorded with its period.  The caller compares
// the frames with the model (dut/dog/dv/dog_compare.py).
// Period c: the inputs set in it are taken at the rising edge that ends it;
// the outputs read in it are those after the rising edge that began it.
//
// Stimulus (little-endian): "SQDOG001", u32 seed, then ops:
//   1 FRAME u8 idle_percent u32 n, n bytes (s_sof_i with the first; before
//     each pixel, idle cycles while a draw < idle_percent; n < W*H cuts the
//     frame) | 2 IDLE u32 cycles | 3 RESET u32 cycles (rst_ni low) | 0 END.
// Result: "SQDRS001", u32 W, u32 H, then records:
//   'F' u8 octave, u8 layer, u32 n, u32 first period, u32 last period,
//       n x u16 G, and for layer >= 1 n x i16 D[layer-1]: one stream frame
//       (n < W_k*H_k: cut by a new (0, 0), a reset or the end of the run);
//   'P' u8 octave, u8 layer, u32 period, u16 row, u16 col, u16 expected row,
//       u16 expected col: an order error (the first 1000);
//   'I' u32 n, n x (u32 first, u32 last): the periods of every frame's first
//       and last input pixel;
//   'E' u32 n, n x u32: the periods err_sof_o was high;
//   'T' u64 total cycles; 'X' u64 reason (0 done, 1 cycle limit).

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "Vdog_pyramid.h"
#include "verilated.h"

namespace {

constexpr int kOct = 4;
constexpr int kGauss = 6;

struct Op {
  uint8_t code = 0;
  uint8_t idle_percent = 0;
  uint32_t arg = 0;
  std::vector<uint8_t> bytes;
};

bool read_exact(FILE* f, void* p, size_t n) { return fread(p, 1, n, f) == n; }

std::vector<Op> load(const char* path, uint32_t* seed) {
  FILE* f = fopen(path, "rb");
  if (!f) {
    perror(path);
    exit(2);
  }
  char magic[8];
  if (!read_exact(f, magic, 8) || memcmp(magic, "SQDOG001", 8) != 0 || !read_exact(f, seed, 4)) {
    fprintf(stderr, "%s: not a pyramid stimulus file\n", path);
    exit(2);
  }
  std::vector<Op> ops;
  for (;;) {
    Op op;
    if (!read_exact(f, &op.code, 1) || op.code == 0) break;
    bool ok = true;
    if (op.code == 1) {
      ok = read_exact(f, &op.idle_percent, 1) && read_exact(f, &op.arg, 4);
      op.bytes.resize(op.arg);
      ok = ok && op.arg > 0 && read_exact(f, op.bytes.data(), op.arg);
    } else if (op.code == 2 || op.code == 3) {
      ok = read_exact(f, &op.arg, 4) && op.arg > 0;
    } else {
      ok = false;
    }
    if (!ok) {
      fprintf(stderr, "%s: malformed op %u\n", path, op.code);
      exit(2);
    }
    ops.push_back(std::move(op));
  }
  fclose(f);
  return ops;
}

// xorshift32: the idle pattern is the seed's, on every machine.
uint32_t next_rand(uint32_t* s) {
  uint32_t x = *s;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  return *s = x;
}

void put8(FILE* o, uint8_t v) { fwrite(&v, 1, 1, o); }
void put16(FILE* o, uint16_t v) { fwrite(&v, 2, 1, o); }
void put32(FILE* o, uint32_t v) { fwrite(&v, 4, 1, o); }
void put64(FILE* o, uint64_t v) { fwrite(&v, 8, 1, o); }

// Bits [lsb, lsb+width) of a Verilator wide port (width <= 32).
uint32_t bits(const uint32_t* words, uint32_t lsb, uint32_t width) {
  uint64_t v = words[lsb / 32];
  if ((lsb % 32) + width > 32) v |= static_cast<uint64_t>(words[lsb / 32 + 1]) << 32;
  return static_cast<uint32_t>((v >> (lsb % 32)) & ((1ULL << width) - 1));
}

uint32_t clog2(uint32_t n) {
  uint32_t b = 0;
  while ((1U << b) < n) ++b;
  return b;
}

// One layer stream being assembled into frames, written as they close.
struct Stream {
  int octave = 0, layer = 0;
  uint32_t w = 0, h = 0;
  uint32_t first = 0, last = 0;
  std::vector<uint16_t> g;
  std::vector<int16_t> d;

  void close(FILE* o) {
    if (g.empty()) return;
    fputc('F', o);
    put8(o, static_cast<uint8_t>(octave));
    put8(o, static_cast<uint8_t>(layer));
    put32(o, static_cast<uint32_t>(g.size()));
    put32(o, first);
    put32(o, last);
    fwrite(g.data(), 2, g.size(), o);
    if (layer > 0) fwrite(d.data(), 2, d.size(), o);
    g.clear();
    d.clear();
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s STIMULUS RESULT [MAX_CYCLES]\n", argv[0]);
    return 2;
  }
  uint32_t seed = 1;
  std::vector<Op> ops = load(argv[1], &seed);
  if (seed == 0) seed = 1;  // xorshift's fixed point
  const uint64_t max_cycles = argc > 3 ? strtoull(argv[3], nullptr, 10) : 4000000000ULL;
  FILE* out = fopen(argv[2], "wb");
  if (!out) {
    perror(argv[2]);
    return 2;
  }
  auto ctx = std::make_unique<VerilatedContext>();
  auto top = std::make_unique<Vdog_pyramid>(ctx.get());
  // Parameters are not visible as C++ constants; the harness is told them.
  const uint32_t w = SQ_W, h = SQ_H;
  const uint32_t roww = clog2(h), colw = clog2(w);
  // Done once nothing came out for this long after the last op: the
  // deepest latency is octave 3's, some 40 of its rows of 8 input rows each.
  const uint64_t quiet_limit = 64ULL * w + 4096;
  fwrite("SQDRS001", 1, 8, out);
  put32(out, w);
  put32(out, h);

  Stream streams[kOct][kGauss];
  for (int k = 0; k < kOct; ++k) {
    for (int i = 0; i < kGauss; ++i) {
      streams[k][i].octave = k;
      streams[k][i].layer = i;
      streams[k][i].w = w >> k;
      streams[k][i].h = h >> k;
    }
  }
  auto close_all = [&]() {
    for (auto& row : streams)
      for (Stream& s : row) s.close(out);
  };

  auto reset = [&](uint32_t cycles) {
    top->rst_ni = 0;
    for (uint32_t i = 0; i < cycles; ++i) {
      top->clk_i = 0;
      top->eval();
      top->clk_i = 1;
      top->eval();
    }
    top->rst_ni = 1;
  };
  top->s_valid_i = 0;
  top->s_sof_i = 0;
  top->s_data_i = 0;
  reset(4);

  std::vector<uint32_t> in_periods, err_periods;
  uint32_t n_order = 0;
  size_t pc = 0, pos = 0;
  uint32_t wait = 0;
  uint64_t cycle = 0, quiet = 0;
  int reason = 0;
  for (;; ++cycle) {
    if (cycle >= max_cycles) {
      reason = 1;
      break;
    }
    const Op* op = pc < ops.size() ? &ops[pc] : nullptr;
    if (op && op->code == 3) {
      close_all();
      reset(op->arg);
      ++pc;
      continue;
    }
    top->clk_i = 0;
    top->s_valid_i = 0;
    top->s_sof_i = 0;
    bool send = false;
    if (op && op->code == 1) {
      // The first pixel of a frame comes without a draw.
      send = pos == 0 || next_rand(&seed) % 100 >= op->idle_percent;
      if (send) {
        top->s_valid_i = 1;
        top->s_sof_i = pos == 0;
        top->s_data_i = op->bytes[pos];
      }
    }
    top->eval();
    bool any = false;
    for (int k = 0; k < kOct; ++k) {
      for (int i = 0; i < kGauss; ++i) {
        const int s = k * kGauss + i;
        if (!((top->m_valid_o >> s) & 1)) continue;
        any = true;
        Stream& st = streams[k][i];
        const uint32_t row = bits(top->m_row_o.data(), s * roww, roww);
        const uint32_t col = bits(top->m_col_o.data(), s * colw, colw);
        const uint32_t g = bits(top->m_gauss_o.data(), s * 12, 12);
        const uint32_t n = static_cast<uint32_t>(st.g.size());
        const uint32_t er = n / st.w, ec = n % st.w;
        if (row == 0 && col == 0) {
          st.close(out);
        } else if (row != er || col != ec || n >= st.w * st.h) {
          if (n_order < 1000) {
            fputc('P', out);
            put8(out, static_cast<uint8_t>(k));
            put8(out, static_cast<uint8_t>(i));
            put32(out, static_cast<uint32_t>(cycle));
            put16(out, static_cast<uint16_t>(row));
            put16(out, static_cast<uint16_t>(col));
            put16(out, static_cast<uint16_t>(er));
            put16(out, static_cast<uint16_t>(ec));
          }
          ++n_order;
          continue;
        }
        if (st.g.empty()) st.first = static_cast<uint32_t>(cycle);
        st.last = static_cast<uint32_t>(cycle);
        st.g.push_back(static_cast<uint16_t>(g));
        if (i > 0) {
          const int ds = k * (kGauss - 1) + (i - 1);
          const uint32_t d = bits(top->m_dog_o.data(), ds * 13, 13);
          st.d.push_back(static_cast<int16_t>(d & 0x1000 ? static_cast<int32_t>(d) - 0x2000 : d));
        }
        if (st.g.size() == st.w * st.h) st.close(out);
      }
    }
    quiet = any ? 0 : quiet + 1;
    if (top->err_sof_o) err_periods.push_back(static_cast<uint32_t>(cycle));
    top->clk_i = 1;
    top->eval();
    if (send) {
      if (pos == 0) {
        in_periods.push_back(static_cast<uint32_t>(cycle));
        in_periods.push_back(static_cast<uint32_t>(cycle));
      }
      in_periods.back() = static_cast<uint32_t>(cycle);
      if (++pos == op->bytes.size()) {
        pos = 0;
        ++pc;
      }
    } else if (op && op->code == 2) {
      if (wait == 0) wait = op->arg;
      if (wait <= 1) {
        wait = 0;
        ++pc;
      } else {
        --wait;
      }
    }
    if (!op && quiet >= quiet_limit) break;
  }
  top->final();
  close_all();

  fputc('I', out);
  put32(out, static_cast<uint32_t>(in_periods.size() / 2));
  fwrite(in_periods.data(), 4, in_periods.size(), out);
  fputc('E', out);
  put32(out, static_cast<uint32_t>(err_periods.size()));
  fwrite(err_periods.data(), 4, err_periods.size(), out);
  fputc('T', out);
  put64(out, cycle);
  fputc('X', out);
  put64(out, static_cast<uint64_t>(reason));
  fclose(out);
  return reason == 0 ? 0 : 3;
}
