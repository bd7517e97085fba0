// Fault-injection harness of frontend_top (gvsp_rx into bayer_demosaic): the
// front end's adapter on the fault-injection core (fi_core.h), outcomes
// judged frame by frame against the golden run (fault_injection/README.md,
// "The front end").
//
// The replay is frontend_tb.cpp's (dut/frontend/dv/harness): the same
// stimulus file (Ethernet frames at one byte per clock while s_tready_o, idle
// gaps, end-of-stream strobes, resets), the same four reset cycles before it,
// the same capture of the two output stages and the same completion rule
// (every op done, neither stream moving for 8*W + 256 cycles), so a golden
// run here delivers the frames and counters of a frontend_tb run of the same
// file.
//
// golden STIM SITES GOLDEN K [FRAMES]
//   GOLDEN ("SQFIFE01"): cycles, the REQ-RX counters, every RAM access, a
//   checkpoint every K cycles (state hashes, output beats so far, the RAM
//   words), the output beat streams and every frame of both stages; FRAMES
//   (optional) gets the frames and counters in frontend_tb.cpp's result format.
// inject STIM SITES GOLDEN FAULTS MAX_CYCLES CONVERGE
//   One line per fault on stdout:
//     R id status cycles frames_eq counters_eq state_eq early
//       lost_b extra_b silent_b flagged_b meta_b lost_f extra_f silent_f
//       flagged_f meta_f px_mosaic px_rgb px_grey counter0 .. counter17
//   _b is the receiver's stage (mosaic), _f the demosaic's (RGB and grey).
//   Classification is the Python side's (the plugin, fault_injection/blocks/).
//
// Frames are compared by stage: paired in order when both runs delivered as
// many, else by block_id in order (a golden frame with no partner is lost, a
// faulty frame with none extra).  A paired frame differs when its
// frame_count, block_id, flags, size or any pixel does; it is "flagged" when
// the only metadata change is flags raised (none cleared), "silent"
// otherwise.  px_* count differing pixels over all paired frames (a missing
// or surplus pixel counts as differing): mosaic bytes, RGB triples, grey.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "Vfrontend_top.h"
#include "Vfrontend_top___024root.h"
#include "fi_core.h"

// Verilator's settle region of the model (not in the public header).
void Vfrontend_top___024root___eval_settle(Vfrontend_top___024root* vlSelf);

namespace {

using sq::fi::WordAccess;

constexpr int kCounters = 18;  // REQ-RX-15 counters, RxCounters order

struct Frame {
  uint16_t fc = 0, bid = 0, flags = 0;
  uint64_t sof = 0, eof = 0;
  std::vector<uint32_t> px;  // mosaic byte, or R | G << 8 | B << 16 | grey << 24
};

struct Capture {
  bool open = false;
  uint64_t sof = 0;
  std::vector<uint32_t> px;
};

// The metadata word that follows a frame's last beat in a stage's stream.
uint64_t meta_word(uint16_t fc, uint16_t bid, uint16_t flags) {
  return (1ULL << 63) | fc | (uint64_t(bid) << 16) | (uint64_t(flags) << 32);
}

struct Checkpoint {
  uint64_t cycle, hash, hash_nr, nb, nf;  // hash_nr: without the traced RAMs
};

struct Golden : sq::fi::GoldenBase {
  uint64_t snap_bytes = 0;
  std::vector<uint32_t> counters;
  std::vector<Checkpoint> checkpoints;
  std::vector<uint64_t> sb, sf;  // output streams: every valid beat, a metadata word per frame
  std::vector<Frame> fb, ff;     // the frames of the two stages
  std::vector<uint8_t> snaps;    // the traced RAMs' storage at every checkpoint
};

void put_frames(FILE* f, const std::vector<Frame>& frames) {
  for (const Frame& fr : frames) {
    const uint16_t meta[4] = {fr.fc, fr.bid, fr.flags, 0};
    const uint64_t span[3] = {fr.sof, fr.eof, fr.px.size()};
    fwrite(meta, 2, 4, f);
    fwrite(span, 8, 3, f);
    fwrite(fr.px.data(), 4, fr.px.size(), f);
  }
}

void get_frames(sq::fi::GoldenReader& r, std::vector<Frame>& frames, uint64_t n) {
  frames.resize(n);
  for (Frame& fr : frames) {
    uint16_t meta[4];
    uint64_t span[3];
    r.get(meta, 8);
    r.get(span, 24);
    if (!r.ok()) return;
    fr.fc = meta[0];
    fr.bid = meta[1];
    fr.flags = meta[2];
    fr.sof = span[0];
    fr.eof = span[1];
    fr.px.resize(span[2]);
    r.get(fr.px);
  }
}

// ---- Frame-level comparison ----

struct StageDiff {
  uint64_t lost = 0, extra = 0, silent = 0, flagged = 0, meta = 0;
  uint64_t px_a = 0, px_b = 0;  // mosaic bytes | RGB triples, and grey values
};

StageDiff compare_stage(const std::vector<Frame>& g, const std::vector<Frame>& c, bool rgb) {
  StageDiff d;
  std::vector<std::pair<size_t, size_t>> pairs;
  if (g.size() == c.size()) {
    for (size_t i = 0; i < g.size(); ++i) pairs.emplace_back(i, i);
  } else {
    size_t j = 0;
    for (size_t i = 0; i < g.size(); ++i) {
      size_t k = j;
      while (k < c.size() && c[k].bid != g[i].bid) ++k;
      if (k == c.size()) {
        ++d.lost;
        continue;
      }
      d.extra += k - j;
      pairs.emplace_back(i, k);
      j = k + 1;
    }
    d.extra += c.size() - j;
  }
  for (auto [i, k] : pairs) {
    const Frame& a = g[i];
    const Frame& b = c[k];
    const size_t n = std::min(a.px.size(), b.px.size());
    const size_t surplus = std::max(a.px.size(), b.px.size()) - n;
    uint64_t pa = surplus, pb = rgb ? surplus : 0;
    for (size_t p = 0; p < n; ++p) {
      const uint32_t x = a.px[p] ^ b.px[p];
      if (!x) continue;
      if (!rgb || (x & 0xFFFFFFu)) ++pa;
      if (rgb && (x >> 24)) ++pb;
    }
    d.px_a += pa;
    d.px_b += pb;
    const bool meta = a.fc != b.fc || a.bid != b.bid || a.flags != b.flags;
    d.meta += meta;
    if (!meta && pa == 0 && pb == 0) continue;
    const bool raised_only =
        a.fc == b.fc && a.bid == b.bid && (b.flags & ~a.flags) != 0 && (a.flags & ~b.flags) == 0;
    if (raised_only)
      ++d.flagged;
    else
      ++d.silent;
  }
  return d;
}

// ---- The bench: stimulus replay (frontend_tb.cpp's), output capture ----

struct Bench : sq::fi::Bench<Vfrontend_top> {
  static constexpr const char* kName = "fi_frontend_tb";
  static constexpr const char* kTop = "frontend_top";
  static constexpr bool kRings = false, kUnaccessedRamRead = true;
  static constexpr const char *kGoldenUsage = " [FRAMES]", *kInjectUsage = "";
  static constexpr int kInjectArgs = 8;
  using Golden = ::Golden;

  sq::EthReplay rp;
  uint64_t quiet = 0, quiet_limit = 0;
  Capture rx_cap, dm_cap;
  std::vector<Frame> fb, ff;
  uint64_t nb = 0, nf = 0;  // beats and metadata words of each stream so far
  // Golden run: the streams are recorded; faulty run: compared with the golden's.
  std::vector<uint64_t> sb, sf;
  const Golden* golden = nullptr;
  bool out_diff = false;

  explicit Bench(const char* stim) {
    uint32_t port = 0, max_payload = 0;
    uint8_t bad_code = 0;
    sq::fi::die_on(sq::load_eth_stimulus(stim, &port, &max_payload, &rp.ops, &bad_code),
                   "front-end stimulus");
    quiet_limit = 8ULL * SQ_W + 256;
    top->cfg_udp_port_i = port;
    top->cfg_max_payload_i = max_payload;
    sq::reset(top.get(), 4);
  }

  void emit(uint64_t v, bool stage_b) {
    uint64_t& n = stage_b ? nb : nf;
    if (recording) (stage_b ? sb : sf).push_back(v);
    if (golden && !out_diff) {
      const std::vector<uint64_t>& g = stage_b ? golden->sb : golden->sf;
      if (n >= g.size() || g[n] != v) out_diff = true;
    }
    ++n;
  }

  // One clock cycle; true when the workload is complete (frontend_tb.cpp's loop body).
  bool step() {
    rp.inputs(top.get());
    top->eval();
    record_accesses();
    bool moved = false;
    if (top->bayer_valid_o) {
      moved = true;
      if (top->bayer_sof_o) rx_cap = Capture{true, cycle, {}};
      if (rx_cap.open) rx_cap.px.push_back(top->bayer_data_o);
      emit(
          top->bayer_data_o | (uint64_t(top->bayer_sof_o) << 8) | (uint64_t(top->bayer_eof_o) << 9),
          true);
    }
    if (top->m_valid_o) {
      moved = true;
      const uint32_t px = top->m_r_o | (uint32_t(top->m_g_o) << 8) | (uint32_t(top->m_b_o) << 16) |
                          (uint32_t(top->m_grey_o) << 24);
      if (top->m_sof_o) dm_cap = Capture{true, cycle, {}};
      if (dm_cap.open) dm_cap.px.push_back(px);
      emit(px | (uint64_t(top->m_sof_o) << 32) | (uint64_t(top->m_eol_o) << 33) |
               (uint64_t(top->m_eof_o) << 34),
           false);
    }
    if (top->bayer_valid_o && top->bayer_eof_o && rx_cap.open) {
      fb.push_back({top->bayer_frame_count_o, top->bayer_block_id_o, top->bayer_flags_o, rx_cap.sof,
                    cycle, std::move(rx_cap.px)});
      rx_cap = Capture{};
      emit(meta_word(top->bayer_frame_count_o, top->bayer_block_id_o, top->bayer_flags_o), true);
    }
    if (top->m_valid_o && top->m_eof_o && dm_cap.open) {
      ff.push_back({top->m_frame_count_o, top->m_block_id_o, top->m_flags_o, dm_cap.sof, cycle,
                    std::move(dm_cap.px)});
      dm_cap = Capture{};
      emit(meta_word(top->m_frame_count_o, top->m_block_id_o, top->m_flags_o), false);
    }
    if (rp.clock(top.get())) rx_cap.open = dm_cap.open = false;  // cut by reset: not delivered
    moved |= rp.accepted;
    quiet = moved ? 0 : quiet + 1;
    ++cycle;
    return rp.pc >= rp.ops.size() && quiet >= quiet_limit;
  }

  void settle() { Vfrontend_top___024root___eval_settle(top->rootp); }

  // skip_rams: leave out the traced RAMs (compared word by word instead).
  uint64_t state_hash(bool skip_rams = false) const {
    // The sites, then the bench's own state: it decides the DUT's future inputs and captures.
    const uint64_t open = (uint64_t(rp.in_reset) << 2) | (uint64_t(rx_cap.open) << 1) | dm_cap.open;
    return sq::fi::mix(hash_sites(0x5173'6674'6665'6931ULL, false, skip_rams), rp.pc, rp.pos,
                       rp.wait, open, std::min(quiet, quiet_limit));
  }

  std::vector<uint32_t> counters() const {
    std::vector<uint32_t> c;
    for (int i = 0; i < kCounters; ++i) c.push_back(top->rx_cnt_o[i]);
    return c;
  }

  // ---- The golden run ----

  void checkpoint(Golden& g) {
    g.checkpoints.push_back({cycle, state_hash(), state_hash(true), nb, nf});
    g.snap_bytes = sq::fi::snapshot(sites, g.snaps);
  }

  int finish_golden(Golden& g, const char* path, const char* frames_path) {
    g.counters = counters();
    g.sb = sb;
    g.sf = sf;
    g.fb = fb;
    g.ff = ff;
    const uint64_t hdr[12] = {
        g.cycles,          g.final_hash,      g.interval,           g.snap_bytes,
        g.counters.size(), g.accesses.size(), g.checkpoints.size(), g.sb.size(),
        g.sf.size(),       g.fb.size(),       g.ff.size(),          g.snaps.size()};
    {
      sq::fi::GoldenWriter w(path, "SQFIFE01", hdr, 12);
      w.put(g.counters);
      w.put(g.accesses);
      w.put(g.checkpoints);
      w.put(g.sb);
      w.put(g.sf);
      put_frames(w.file(), g.fb);
      put_frames(w.file(), g.ff);
      w.put(g.snaps);
    }
    if (frames_path) write_frames(frames_path, g.counters);
    printf("golden cycles=%llu frames=%zu/%zu sites=%zu\n",
           static_cast<unsigned long long>(g.cycles), g.fb.size(), g.ff.size(), sites.size());
    return 0;
  }

  // The frames and counters in frontend_tb.cpp's result format ("SQFRE001").
  void write_frames(const char* path, const std::vector<uint32_t>& counts) const {
    FILE* o = fopen(path, "wb");
    if (!o) sq::fi::die("cannot write the frames file");
    sq::put_head(o, "SQFRE001", SQ_W, SQ_H);
    auto frames = [&](char tag, const std::vector<Frame>& fs, uint32_t bytes_per_px) {
      for (const Frame& fr : fs) {
        std::vector<uint8_t> bytes;
        for (uint32_t p : fr.px)
          for (uint32_t b = 0; b < bytes_per_px; ++b) bytes.push_back(uint8_t(p >> (8 * b)));
        sq::put_eth_frame(o, tag, fr.fc, fr.bid, fr.flags, fr.sof, fr.eof, bytes, bytes_per_px);
      }
    };
    // frontend_tb.cpp writes each frame when it ends; the two stages interleave
    // there, but a reader sorts them by stage, so stage order is the same data.
    frames('B', fb, 1);
    frames('F', ff, 4);
    fputc('C', o);
    fwrite(counts.data(), 4, counts.size(), o);
    fputc('Q', o);
    sq::put64(o, rp.tready_low);
    // frontend_tb.cpp counts its total from 0 at the first edge after reset.
    sq::put_end(o, cycle - 1, 0);
    fclose(o);
  }

  static Golden read_golden(const char* path) {
    uint64_t hdr[12];
    sq::fi::GoldenReader r(path, "SQFIFE01", hdr, 12, "front-end ");
    Golden g;
    g.from_header(hdr);
    g.snap_bytes = hdr[3];
    r.take(g.counters, hdr[4]);
    r.take(g.accesses, hdr[5]);
    r.take(g.checkpoints, hdr[6]);
    r.take(g.sb, hdr[7]);
    r.take(g.sf, hdr[8]);
    get_frames(r, g.fb, hdr[9]);
    get_frames(r, g.ff, hdr[10]);
    r.take(g.snaps, hdr[11]);
    r.done();
    return g;
  }

  // ---- Injection ----

  sq::fi::Tails tails(const Golden& g) const {
    // The fields after "frames_eq counters_eq state_eq early" of a run that
    // ended with the golden run's frames and counters.
    std::string eq = " 0 0 0 0 0 0 0 0 0 0 0 0 0";
    for (uint32_t c : g.counters) eq += " " + std::to_string(c);
    return {" 1 1 1 1" + eq, " 1 1 0 1" + eq, ""};
  }

  void watch(const Golden& g) { golden = &g; }

  // At checkpoint k: does the rest of the run equal the golden run's?  0 (not
  // known), 'C' (masked: the state and every output so far are the golden
  // run's, or differ only in RAM words the golden run writes before it reads)
  // or 'L' (latent: some of those words are never accessed again).  REQ-FI-5.
  char decide(const Golden& g, const WordAccess& wa, size_t k) const {
    const Checkpoint& cp = g.checkpoints[k];
    if (out_diff || cp.nb != nb || cp.nf != nf) return 0;
    if (cp.hash == state_hash()) return 'C';
    if (cp.hash_nr != state_hash(true)) return 0;
    return wa.verdict_snapshot(cycle, g.snaps.data() + k * g.snap_bytes);
  }

  std::string at_checkpoint(const Golden& g, const WordAccess& wa, size_t k, const sq::fi::Fault&) {
    const char d = decide(g, wa, k);
    return d ? std::string(1, d) + " " + std::to_string(cycle) : "";
  }

  std::string result(const Golden& g, const sq::fi::Fault&) {
    const StageDiff db = compare_stage(g.fb, fb, false);
    const StageDiff df = compare_stage(g.ff, ff, true);
    const std::vector<uint32_t> now = counters();
    const bool frames_eq = !db.lost && !db.extra && !db.silent && !db.flagged && !df.lost &&
                           !df.extra && !df.silent && !df.flagged;
    std::string msg = "D " + std::to_string(cycle);
    for (uint64_t v :
         {uint64_t(frames_eq), uint64_t(now == g.counters), uint64_t(state_hash() == g.final_hash),
          uint64_t(0), db.lost, db.extra, db.silent, db.flagged, db.meta, df.lost, df.extra,
          df.silent, df.flagged, df.meta, db.px_a, df.px_a, df.px_b})
      msg += " " + std::to_string(v);
    for (uint32_t c : now) msg += " " + std::to_string(c);
    return msg;
  }
};

}  // namespace

int main(int argc, char** argv) { return sq::fi::run<Bench>(argc, argv); }
