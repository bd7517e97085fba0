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
#include <memory>
#include <vector>

#include "../../../dv/harness/sq_tb.h"
#include "Vdog_pyramid.h"
#include "verilated.h"

namespace {

constexpr int kOct = 4;
constexpr int kGauss = 6;

// One layer stream being assembled into frames, written as they close.
struct Stream {
  int octave = 0, layer = 0;
  uint32_t w = 0, h = 0;
  uint32_t first = 0, last = 0;
  std::vector<uint16_t> g;
  std::vector<int16_t> d;

  void close(FILE* o) {
    if (g.empty()) return;
    sq::put_layer_frame(o, octave, layer, first, last, g, d);
    g.clear();
    d.clear();
  }
};

}  // namespace

int main(int argc, char** argv) {
  sq::FrameReplay rp;
  const sq::Run run =
      sq::start(argc, argv, "pyramid stimulus", [&](const char* path, uint8_t* bad_code) {
        return sq::load_dog_stimulus(path, &rp.seed, &rp.ops, bad_code);
      });
  FILE* out = run.out;
  auto ctx = std::make_unique<VerilatedContext>();
  auto top = std::make_unique<Vdog_pyramid>(ctx.get());
  // Parameters are not visible as C++ constants; the harness is told them.
  const uint32_t w = SQ_W, h = SQ_H;
  const uint32_t roww = sq::clog2(h), colw = sq::clog2(w);
  // Done once nothing came out for this long after the last op: the
  // deepest latency is octave 3's, some 40 of its rows of 8 input rows each.
  const uint64_t quiet_limit = 64ULL * w + 4096;
  sq::put_head(out, "SQDRS001", w, h);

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

  top->s_valid_i = 0;
  top->s_sof_i = 0;
  top->s_data_i = 0;
  sq::reset(top.get(), 4);

  std::vector<uint32_t> in_periods, err_periods;
  uint32_t n_order = 0;
  uint64_t cycle = 0, quiet = 0;
  const uint64_t reason = sq::run_cycles(run.max_cycles, &cycle, [&] {
    if (rp.pc < rp.ops.size() && rp.ops[rp.pc].code == 3) {  // RESET: one period
      close_all();
      sq::reset(top.get(), rp.ops[rp.pc].arg);
      ++rp.pc;
      return false;
    }
    rp.inputs(top.get());
    top->eval();
    bool any = false;
    for (int k = 0; k < kOct; ++k) {
      for (int i = 0; i < kGauss; ++i) {
        const int s = k * kGauss + i;
        if (!((top->m_valid_o >> s) & 1)) continue;
        any = true;
        Stream& st = streams[k][i];
        const uint32_t row = sq::bits(top->m_row_o.data(), s * roww, roww);
        const uint32_t col = sq::bits(top->m_col_o.data(), s * colw, colw);
        const uint32_t g = sq::bits(top->m_gauss_o.data(), s * 12, 12);
        const uint32_t n = static_cast<uint32_t>(st.g.size());
        const uint32_t er = n / st.w, ec = n % st.w;
        if (row == 0 && col == 0) {
          st.close(out);
        } else if (row != er || col != ec || n >= st.w * st.h) {
          if (n_order < 1000) {
            fputc('P', out);
            sq::put8(out, static_cast<uint8_t>(k));
            sq::put8(out, static_cast<uint8_t>(i));
            sq::put32(out, static_cast<uint32_t>(cycle));
            sq::put16(out, static_cast<uint16_t>(row));
            sq::put16(out, static_cast<uint16_t>(col));
            sq::put16(out, static_cast<uint16_t>(er));
            sq::put16(out, static_cast<uint16_t>(ec));
          }
          ++n_order;
          continue;
        }
        if (st.g.empty()) st.first = static_cast<uint32_t>(cycle);
        st.last = static_cast<uint32_t>(cycle);
        st.g.push_back(static_cast<uint16_t>(g));
        if (i > 0) {
          const int ds = k * (kGauss - 1) + (i - 1);
          const uint32_t d = sq::bits(top->m_dog_o.data(), ds * 13, 13);
          st.d.push_back(static_cast<int16_t>(d & 0x1000 ? static_cast<int32_t>(d) - 0x2000 : d));
        }
        if (st.g.size() == st.w * st.h) st.close(out);
      }
    }
    quiet = any ? 0 : quiet + 1;
    if (top->err_sof_o) err_periods.push_back(static_cast<uint32_t>(cycle));
    if (rp.send) {
      if (rp.pos == 0) {
        in_periods.push_back(static_cast<uint32_t>(cycle));
        in_periods.push_back(static_cast<uint32_t>(cycle));
      }
      in_periods.back() = static_cast<uint32_t>(cycle);
    }
    rp.clock(top.get());
    return !rp.op && quiet >= quiet_limit;
  });
  top->final();
  close_all();

  fputc('I', out);
  sq::put32(out, static_cast<uint32_t>(in_periods.size() / 2));
  fwrite(in_periods.data(), 4, in_periods.size(), out);
  sq::put_list(out, 'E', err_periods);
  sq::put_end(out, cycle, reason);
  fclose(out);
  return reason == 0 ? 0 : 3;
}
