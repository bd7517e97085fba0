// Fault-injection harness of dog_pyramid (the Gaussian and DoG pyramid): the
// pyramid's adapter on the fault-injection core (fi_core.h), outcomes judged
// layer by layer against the golden run (fault_injection/README.md, "The
// pyramid").
//
// The replay is dog_tb.cpp's (dut/dog/dv/harness): the same stimulus file
// (grey frames at one pixel per clock or with seeded idle cycles, idle gaps,
// resets), the same four reset cycles before it and the same assembly of the
// 24 layer streams into frames (a frame starts at its (0, 0) and takes the
// values in raster order; a value at any other position is an order error,
// dropped).  Two differences: a RESET op's cycles are counted (a fault's
// cycle counts every rising edge), and the run completes once every op is
// done and no stream has moved for 8*W + 256 cycles (dog_tb.cpp waits
// 64*W + 4096, a margin for full-size frames; here every child that runs to
// the end pays it).
//
// golden STIM SITES GOLDEN K [FRAMES]
//   GOLDEN ("SQFIDG01"): cycles, every RAM access, a checkpoint every K
//   cycles (state hashes, beats of every stream so far, the RAM words), the
//   beat streams, err_sof_o's pulses and the input frames; FRAMES (optional)
//   gets the layer frames in dog_tb.cpp's result format.
// inject STIM SITES GOLDEN FAULTS MAX_CYCLES CONVERGE WORK
//   One line per fault on stdout:
//     R id status cycles out_eq state_eq early marks err_missing dfile recs
//   (the fields after cycles only for done).  marks: bit j set when err_sof_o
//   pulsed where the golden run's did not, marking input frame j as
//   abandoned (the frame open before the latest s_sof_i); err_missing:
//   golden pulses the run lacks.  recs: "-" or, comma separated, every
//   (frame slot, stream) that differs as "j.s.lost.extra.cut.order.gd.dd"
//   (s = 6k + i for G[k][i]; gd, dd the differing G[k][i] and D[k][i-1]
//   values, a missing value counting as differing).  dfile 1: WORK/dd-ID.bin
//   holds the DoG values of every complete frame whose D differs ("j k i 0"
//   bytes, u32 n, n x i16), for the keypoint-level judgement of
//   the pyramid's plugin (fault_injection/blocks/).
//
// A faulty stream's frames are paired with the golden run's by time: frame j
// of a stream owns the cycles from the midpoint between the golden frames
// j-1 and j to the midpoint between j and j+1; the first faulty frame that
// starts there pairs with golden frame j, any other is extra, and a golden
// frame with none is lost.  Order errors fall in the slot of their cycle.
//
// Early decisions (REQ-FI-5): a RAM word struck before a write in the golden
// run's access trace is masked, one never accessed again latent; at a
// checkpoint where the state equals the golden run's (RAM words the golden
// run writes before it reads aside), the rest of the run is the golden run's.
// With the outputs so far equal that is masked (or latent); with outputs that
// differ, the child appends the golden run's remaining beats and pulses and
// judges at once, which is what running on would give.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "Vdog_pyramid.h"
#include "Vdog_pyramid___024root.h"
#include "fi_core.h"

// Verilator's settle region of the model (not in the public header).
void Vdog_pyramid___024root___eval_settle(Vdog_pyramid___024root* vlSelf);

namespace {

using sq::fi::WordAccess;

constexpr int kOct = 4;
constexpr int kGauss = 6;
constexpr int kStreams = kOct * kGauss;  // stream s = 6k + i carries G[k][i] (and D[k][i-1])

// A beat: G (12 bits), D (13), row (11), column (11).
constexpr int kDShift = 12, kRowShift = 25, kColShift = 36;

struct Checkpoint {
  uint64_t cycle, hash, hash_nr, nerr;  // hash_nr: without the traced RAMs
  uint64_t nb[kStreams];                // beats of every stream so far
};

struct Golden : sq::fi::GoldenBase {
  uint64_t snap_bytes = 0;
  std::vector<Checkpoint> checkpoints;
  std::vector<uint64_t> errs, sofs, lasts;
  std::vector<uint64_t> beats[kStreams];
  std::vector<uint32_t> when[kStreams];
  std::vector<uint8_t> snaps;
};

// ---- Layer frames ----

struct Frame {
  uint32_t first = 0, last = 0;
  std::vector<uint64_t> v;
};

struct Assembled {
  std::vector<Frame> frames;
  std::vector<uint32_t> order;  // cycles of the values out of raster order
};

// dog_tb.cpp's rule: a value at (0, 0) starts a frame, any other must be the
// open frame's next position; a frame closes at W_k*H_k values.
Assembled assemble(const std::vector<uint64_t>& beats, const std::vector<uint32_t>& when,
                   uint32_t w, uint32_t h) {
  Assembled a;
  Frame cur;
  bool open = false;
  for (size_t n = 0; n < beats.size(); ++n) {
    const uint64_t b = beats[n];
    const uint32_t row = (b >> kRowShift) & 0x7FF, col = (b >> kColShift) & 0x7FF;
    if (row == 0 && col == 0) {
      if (open && !cur.v.empty()) a.frames.push_back(std::move(cur));
      cur = Frame{when[n], when[n], {}};
      open = true;
    } else {
      const size_t got = open ? cur.v.size() : 0;
      if (!open || row != got / w || col != got % w || got >= size_t(w) * h) {
        a.order.push_back(when[n]);
        continue;
      }
    }
    cur.v.push_back(b);
    cur.last = when[n];
    if (cur.v.size() == size_t(w) * h) {
      a.frames.push_back(std::move(cur));
      cur = Frame{};
      open = false;
    }
  }
  if (open && !cur.v.empty()) a.frames.push_back(std::move(cur));
  return a;
}

struct Rec {
  uint32_t lost = 0, extra = 0, cut = 0, order = 0;
  uint64_t gd = 0, dd = 0;
  int paired = -1;  // index of the faulty frame paired with golden frame j
  bool any() const { return lost || extra || cut || order || gd || dd; }
};

size_t slot_of(const std::vector<Frame>& g, uint32_t t) {
  size_t j = 0;
  while (j + 1 < g.size() && uint64_t(t) * 2 >= uint64_t(g[j].first) + g[j + 1].first) ++j;
  return j;
}

// The per-frame differences of one stream against the golden frames.
std::vector<Rec> compare_stream(const std::vector<Frame>& g, const Assembled& f, int layer) {
  std::vector<Rec> rec(std::max<size_t>(g.size(), 1));
  for (size_t n = 0; n < f.frames.size(); ++n) {
    Rec& r = rec[slot_of(g, f.frames[n].first)];
    if (r.paired < 0 && !g.empty())
      r.paired = static_cast<int>(n);
    else
      ++r.extra;
  }
  for (uint32_t t : f.order) ++rec[slot_of(g, t)].order;
  for (size_t j = 0; j < g.size(); ++j) {
    Rec& r = rec[j];
    const size_t gn = g[j].v.size();
    if (r.paired < 0) {
      r.lost = 1;
      r.gd = gn;
      r.dd = layer ? gn : 0;
      continue;
    }
    const std::vector<uint64_t>& fv = f.frames[r.paired].v;
    const size_t n = std::min(gn, fv.size());
    r.cut = fv.size() < gn;
    uint64_t gd = gn - n, dd = layer ? gn - n : 0;
    for (size_t p = 0; p < n; ++p) {
      const uint64_t x = g[j].v[p] ^ fv[p];
      gd += (x & 0xFFF) != 0;
      dd += ((x >> kDShift) & 0x1FFF) != 0;
    }
    r.gd = gd;
    r.dd = dd;
  }
  return rec;
}

// A beat's D value, sign-extended from 13 bits.
int16_t dog_value(uint64_t beat) {
  const uint32_t d = (beat >> kDShift) & 0x1FFF;
  return static_cast<int16_t>(d & 0x1000 ? int32_t(d) - 0x2000 : int32_t(d));
}

// ---- The bench: stimulus replay, the 24 beat streams ----

struct Bench : sq::fi::Bench<Vdog_pyramid> {
  static constexpr const char* kName = "fi_dog_tb";
  static constexpr const char* kTop = "dog_pyramid";
  static constexpr bool kRings = true, kUnaccessedRamRead = false;
  static constexpr const char *kGoldenUsage = " [FRAMES]", *kInjectUsage = " WORK";
  static constexpr int kInjectArgs = 9;
  using Golden = ::Golden;

  sq::FrameReplay rp;
  uint32_t roww = 0, colw = 0;
  uint64_t quiet = 0, quiet_limit = 0;
  std::vector<uint64_t> beats[kStreams];
  std::vector<uint32_t> when[kStreams];
  std::vector<uint64_t> errs, sofs, lasts;
  const Golden* golden = nullptr;  // a faulty run: compare beats as they come
  bool out_diff = false;
  std::vector<Frame> golden_frames[kStreams];  // the golden run's, assembled
  const char* work = nullptr;                  // inject's WORK

  explicit Bench(const char* stim) {
    uint8_t bad_code = 0;
    sq::fi::die_on(sq::load_dog_stimulus(stim, &rp.seed, &rp.ops, &bad_code), "pyramid stimulus");
    roww = sq::clog2(SQ_H);
    colw = sq::clog2(SQ_W);
    quiet_limit = 8ULL * SQ_W + 256;
    top->s_valid_i = 0;
    top->s_sof_i = 0;
    top->s_data_i = 0;
    sq::reset(top.get(), 4);
  }

  void emit(int s, uint64_t v) {
    beats[s].push_back(v);
    when[s].push_back(static_cast<uint32_t>(cycle));
    if (golden && !out_diff) {
      const std::vector<uint64_t>& g = golden->beats[s];
      const size_t n = beats[s].size() - 1;
      if (n >= g.size() || g[n] != v) out_diff = true;
    }
  }

  bool sample() {
    const uint32_t valid = top->m_valid_o;
    if (!valid) return false;
    for (int s = 0; s < kStreams; ++s) {
      if (!((valid >> s) & 1)) continue;
      const int k = s / kGauss, i = s % kGauss;
      const uint64_t g = sq::bits(top->m_gauss_o.data(), s * 12, 12);
      const uint64_t d = i ? sq::bits(top->m_dog_o.data(), (k * (kGauss - 1) + i - 1) * 13, 13) : 0;
      const uint64_t row = sq::bits(top->m_row_o.data(), s * roww, roww);
      const uint64_t col = sq::bits(top->m_col_o.data(), s * colw, colw);
      emit(s, g | d << kDShift | row << kRowShift | col << kColShift);
    }
    return true;
  }

  // One clock cycle; true when the workload is complete.
  bool step() {
    rp.inputs(top.get());
    top->rst_ni = !(rp.op && rp.op->code == 3);
    top->eval();
    record_accesses();
    const bool moved = sample();
    if (top->err_sof_o) {
      errs.push_back(cycle);
      if (golden && !out_diff) {
        const size_t n = errs.size() - 1;
        if (n >= golden->errs.size() || golden->errs[n] != cycle) out_diff = true;
      }
    }
    if (rp.send) {
      if (rp.pos == 0) {
        sofs.push_back(cycle);
        lasts.push_back(cycle);
      }
      lasts.back() = cycle;
    }
    rp.clock(top.get());
    quiet = moved ? 0 : quiet + 1;
    ++cycle;
    return rp.pc >= rp.ops.size() && quiet >= quiet_limit;
  }

  void settle() { Vdog_pyramid___024root___eval_settle(top->rootp); }

  // skip_rams: leave out the ring slots (compared word by word instead).
  uint64_t state_hash(bool skip_rams = false) const {
    // The sites, then the bench's own state: it decides the DUT's future inputs and completion.
    return sq::fi::mix(hash_sites(0x5173'6674'646f'6731ULL, false, skip_rams), rp.pc, rp.pos,
                       rp.wait, rp.seed, std::min(quiet, quiet_limit));
  }

  void assemble_golden(const Golden& g) {
    for (int s = 0; s < kStreams; ++s) {
      const int k = s / kGauss;
      golden_frames[s] = assemble(g.beats[s], g.when[s], SQ_W >> k, SQ_H >> k).frames;
    }
  }

  // ---- The golden run ----

  void checkpoint(Golden& g) {
    Checkpoint cp{cycle, state_hash(), state_hash(true), errs.size(), {}};
    for (int s = 0; s < kStreams; ++s) cp.nb[s] = beats[s].size();
    g.checkpoints.push_back(cp);
    g.snap_bytes = sq::fi::snapshot(sites, g.snaps);
  }

  int finish_golden(Golden& g, const char* path, const char* frames_path) {
    g.errs = errs;
    g.sofs = sofs;
    g.lasts = lasts;
    for (int s = 0; s < kStreams; ++s) {
      g.beats[s] = std::move(beats[s]);
      g.when[s] = std::move(when[s]);
    }
    uint64_t total = 0;
    for (int s = 0; s < kStreams; ++s) total += g.beats[s].size();
    const uint64_t hdr[12] = {g.cycles,      g.final_hash,      g.interval,
                              g.snap_bytes,  g.accesses.size(), g.checkpoints.size(),
                              g.errs.size(), g.sofs.size(),     kStreams,
                              total,         g.snaps.size(),    0};
    {
      sq::fi::GoldenWriter w(path, "SQFIDG01", hdr, 12);
      w.put(g.accesses);
      w.put(g.checkpoints);
      w.put(g.errs);
      w.put(g.sofs);
      w.put(g.lasts);
      for (int s = 0; s < kStreams; ++s) {
        sq::put64(w.file(), g.beats[s].size());
        w.put(g.beats[s]);
        w.put(g.when[s]);
      }
      w.put(g.snaps);
    }
    assemble_golden(g);
    if (frames_path) write_frames(frames_path, g);
    printf("golden cycles=%llu accesses=%zu sites=%zu\n", static_cast<unsigned long long>(g.cycles),
           g.accesses.size(), sites.size());
    return 0;
  }

  // The layer frames in dog_tb.cpp's result format ("SQDRS001").
  void write_frames(const char* path, const Golden& g) const {
    FILE* o = fopen(path, "wb");
    if (!o) sq::fi::die("cannot write the frames file");
    sq::put_head(o, "SQDRS001", SQ_W, SQ_H);
    for (int s = 0; s < kStreams; ++s) {
      for (const Frame& fr : golden_frames[s]) {
        std::vector<uint16_t> gv;
        std::vector<int16_t> dv;
        for (uint64_t b : fr.v) {
          gv.push_back(b & 0xFFF);
          dv.push_back(dog_value(b));
        }
        sq::put_layer_frame(o, s / kGauss, s % kGauss, fr.first, fr.last, gv, dv);
      }
    }
    fputc('I', o);
    sq::put32(o, static_cast<uint32_t>(g.sofs.size()));
    for (size_t n = 0; n < g.sofs.size(); ++n) {
      sq::put32(o, static_cast<uint32_t>(g.sofs[n]));
      sq::put32(o, static_cast<uint32_t>(g.lasts[n]));
    }
    sq::put_list(o, 'E', std::vector<uint32_t>(g.errs.begin(), g.errs.end()));
    sq::put_end(o, g.cycles, 0);
    fclose(o);
  }

  static Golden read_golden(const char* path) {
    uint64_t hdr[12];
    sq::fi::GoldenReader r(path, "SQFIDG01", hdr, 12, "pyramid ");
    if (hdr[8] != kStreams) r.bad();
    Golden g;
    g.from_header(hdr);
    g.snap_bytes = hdr[3];
    r.take(g.accesses, hdr[4]);
    r.take(g.checkpoints, hdr[5]);
    r.take(g.errs, hdr[6]);
    r.take(g.sofs, hdr[7]);
    r.take(g.lasts, hdr[7]);
    for (int s = 0; s < kStreams; ++s) {
      uint64_t n = 0;
      r.get(&n, 8);
      r.take(g.beats[s], n);
      r.take(g.when[s], n);
    }
    r.take(g.snaps, hdr[10]);
    r.done();
    return g;
  }

  // ---- Injection ----

  void prepare(const Golden& g, const char* work_dir) {
    assemble_golden(g);
    work = work_dir;
  }

  sq::fi::Tails tails(const Golden&) const { return {" 1 1 1 0 0 0 -", " 1 0 1 0 0 0 -", ""}; }

  void watch(const Golden& g) { golden = &g; }

  // At checkpoint k: is the state the golden run's?  0 (no), 'C' (equal, or
  // differing only in RAM words the golden run writes before it reads them) or
  // 'L' (also in words never accessed again).  REQ-FI-5.
  char decide(const Golden& g, const WordAccess& wa, size_t k) const {
    const Checkpoint& cp = g.checkpoints[k];
    if (cp.hash == state_hash()) return 'C';
    if (cp.hash_nr != state_hash(true)) return 0;
    return wa.verdict_snapshot(cycle, g.snaps.data() + k * g.snap_bytes);
  }

  std::string at_checkpoint(const Golden& g, const WordAccess& wa, size_t k,
                            const sq::fi::Fault& ft) {
    const char d = decide(g, wa, k);
    if (!d) return "";
    const Checkpoint& cp = g.checkpoints[k];
    bool same = !out_diff && cp.nerr == errs.size();
    for (int s = 0; same && s < kStreams; ++s) same = cp.nb[s] == beats[s].size();
    if (same) return std::string(1, d) + " " + std::to_string(cycle);
    // From checkpoint k on, the run is the golden run's: its remaining beats and pulses.
    for (int s = 0; s < kStreams; ++s) {
      beats[s].insert(beats[s].end(), g.beats[s].begin() + cp.nb[s], g.beats[s].end());
      when[s].insert(when[s].end(), g.when[s].begin() + cp.nb[s], g.when[s].end());
    }
    errs.insert(errs.end(), g.errs.begin() + cp.nerr, g.errs.end());
    cycle = g.cycles;
    return judge(g, ft, d == 'C', true);
  }

  std::string result(const Golden& g, const sq::fi::Fault& ft) {
    return judge(g, ft, state_hash() == g.final_hash, false);
  }

  // The judgement of a finished run: marks, pulses missing, every differing
  // (frame, stream), and the DoG values of the complete frames whose D differs.
  std::string judge(const Golden& g, const sq::fi::Fault& ft, bool state_eq, bool early) const {
    uint64_t marks = 0, missing = 0;
    for (uint64_t p : errs)
      if (!std::binary_search(g.errs.begin(), g.errs.end(), p)) {
        const int64_t before = std::lower_bound(g.sofs.begin(), g.sofs.end(), p) - g.sofs.begin();
        const int64_t j = std::max<int64_t>(0, before - 2);
        marks |= 1ULL << std::min<int64_t>(j, 63);
      }
    for (uint64_t p : g.errs)
      if (!std::binary_search(errs.begin(), errs.end(), p)) ++missing;
    std::string recs;
    FILE* df = nullptr;
    const std::string dpath = std::string(work) + "/dd-" + std::to_string(ft.id) + ".bin";
    for (int s = 0; s < kStreams; ++s) {
      const int k = s / kGauss, i = s % kGauss;
      const Assembled a = assemble(beats[s], when[s], SQ_W >> k, SQ_H >> k);
      const std::vector<Rec> rec = compare_stream(golden_frames[s], a, i);
      for (size_t j = 0; j < rec.size(); ++j) {
        const Rec& r = rec[j];
        if (!r.any()) continue;
        char buf[160];
        snprintf(buf, sizeof buf, "%s%zu.%d.%u.%u.%u.%u.%llu.%llu", recs.empty() ? "" : ",", j, s,
                 r.lost, r.extra, r.cut, r.order, static_cast<unsigned long long>(r.gd),
                 static_cast<unsigned long long>(r.dd));
        recs += buf;
        if (i == 0 || r.dd == 0 || r.paired < 0 || r.cut) continue;
        if (!df && !(df = fopen(dpath.c_str(), "wb")))
          sq::fi::die("cannot write the DoG difference file");
        const Frame& fr = a.frames[r.paired];
        const uint8_t head[4] = {static_cast<uint8_t>(j), static_cast<uint8_t>(k),
                                 static_cast<uint8_t>(i), 0};
        fwrite(head, 1, 4, df);
        sq::put32(df, static_cast<uint32_t>(fr.v.size()));
        for (uint64_t v : fr.v) sq::put16(df, static_cast<uint16_t>(dog_value(v)));
      }
    }
    if (df) fclose(df);
    const bool out_eq = recs.empty() && !marks && !missing;
    char head[160];
    snprintf(head, sizeof head, "D %llu %d %d %d %llu %llu %d ",
             static_cast<unsigned long long>(cycle), out_eq, state_eq, early,
             static_cast<unsigned long long>(marks), static_cast<unsigned long long>(missing),
             df != nullptr);
    return head + (recs.empty() ? std::string("-") : recs);
  }
};

}  // namespace

int main(int argc, char** argv) { return sq::fi::run<Bench>(argc, argv); }
