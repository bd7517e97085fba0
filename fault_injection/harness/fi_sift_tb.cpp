// Fault-injection harness of sift_core (the keypoint core): the core's
// adapter on the fault-injection core (fi_core.h), its keypoint stream
// judged record by record in Python (fault_injection/README.md, "The
// keypoint core").
//
// The core's input is the RTL pyramid's 24 layer streams.  The pyramid does
// not depend on the core (no back-pressure, no shared state), so the
// stimulus is what the pyramid's own fault-injection harness (fi_dog_tb.cpp)
// delivered in its golden run of the workload's grey frames, cycle by cycle:
// driving it into the core is the run of dog_pyramid into sift_core
// (sift_core_tb.sv) with every upset confined to the core, and no child pays
// for simulating the pyramid again.  Frame metadata are sift_core_tb's:
// sof_i with a frame's first pixel (frame_count counts the frames before,
// block_id is frame_count + 1), eof_i with its last, flags 0; the output is
// always ready.  Stimulus ("SQFISK01", fault_injection/blocks/sift.py): u32
// W, H, frames, contrast, cycles T; T u32 words (bit s: stream s = 6k + i
// has a beat; bit 24 sof, 25 eof, 26 the pyramid's err_sof_o); u64 n, n beats
// in dog_results's packing (G 12 bits, D 13, row 11, column 11).
//
// golden STIM SITES GOLDEN K
//   GOLDEN ("SQFISG01"): cycles, every RAM access, a checkpoint every K
//   cycles (state hashes, beats so far, the traced RAM words), every output
//   beat with the status counters at its cycle, the final counters.
// inject STIM SITES GOLDEN FAULTS MAX_CYCLES CONVERGE WORK
//   One line per fault: R id status cycles out_eq state_eq early file (the
//   fields after cycles only for done); file 1: WORK/kp-ID.bin holds the
//   run's beats and final counters (the golden file's layout) for the judge.
//
// Completion: the stimulus is done and for 4096 cycles no beat left and no
// engine was busy (busy_o still).  Early decisions (REQ-FI-5) as the
// pyramid's: a traced RAM word (the window rings, the line RAMs) struck
// before a write is masked, one never accessed again latent; at a checkpoint
// where the state is the golden run's the rest is the golden run's.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "Vsift_core.h"
#include "Vsift_core___024root.h"
#include "fi_core.h"

// Verilator's settle region of the model (not in the public header).
void Vsift_core___024root___eval_settle(Vsift_core___024root* vlSelf);

namespace {

using sq::fi::WordAccess;

constexpr int kStreams = 24, kWords = 57, kStatus = 12;
constexpr uint32_t kSof = 1u << 24, kEof = 1u << 25, kErr = 1u << 26;
constexpr uint64_t kQuiet = 4096;

// One output beat and the status counters (dropped, lost, det_overflow per
// octave) at its cycle.  Written as it is: fault_injection/blocks/sift_results.py.
struct Beat {
  uint32_t cycle;
  uint8_t kind, pad;
  uint16_t score;
  uint32_t data[kWords];
  uint32_t status[kStatus];
  bool operator==(const Beat& o) const {
    return kind == o.kind && score == o.score && !memcmp(data, o.data, sizeof data);
  }
};

struct Checkpoint {
  uint64_t cycle, hash, hash_nr, nbeats;  // hash_nr: without the traced RAMs
};

struct Golden : sq::fi::GoldenBase {
  uint64_t snap_bytes = 0;
  std::vector<Checkpoint> checkpoints;
  std::vector<Beat> beats;
  std::vector<uint8_t> snaps;
  uint32_t status[kStatus] = {};
};

void set_bits(uint32_t* w, uint32_t lsb, uint32_t width, uint32_t v) {
  for (uint32_t b = 0; b < width; ++b, ++lsb) {
    const uint32_t m = 1u << (lsb % 32);
    w[lsb / 32] = (v >> b & 1) ? (w[lsb / 32] | m) : (w[lsb / 32] & ~m);
  }
}

struct Bench : sq::fi::Bench<Vsift_core> {
  static constexpr const char* kName = "fi_sift_tb";
  static constexpr const char* kTop = "sift_core";
  static constexpr bool kRings = true, kUnaccessedRamRead = false;
  static constexpr const char *kGoldenUsage = "", *kInjectUsage = " WORK";
  static constexpr int kInjectArgs = 9;
  using Golden = ::Golden;

  uint32_t w = 0, h = 0, frames = 0, contrast = 0, rowb = 0, colb = 0;
  std::vector<uint32_t> marks;  // per stimulus cycle
  std::vector<uint64_t> layer;  // the beats, in order
  size_t next = 0;              // the next layer beat
  uint16_t nsof = 0;
  uint64_t quiet = 0;
  uint32_t busy[4] = {};
  std::vector<Beat> beats;
  const Golden* golden = nullptr;  // a faulty run: compare beats as they come
  bool out_diff = false;
  const char* work = nullptr;

  explicit Bench(const char* stim) {
    FILE* f = fopen(stim, "rb");
    if (!f) sq::fi::die("cannot open the stimulus file");
    char magic[8];
    uint32_t hdr[5];
    uint64_t n = 0;
    if (!sq::read_exact(f, magic, 8) || memcmp(magic, "SQFISK01", 8) || !sq::read_exact(f, hdr, 20))
      sq::fi::die("not a keypoint-core stimulus file");
    w = hdr[0], h = hdr[1], frames = hdr[2], contrast = hdr[3];
    marks.resize(hdr[4]);
    if (!sq::read_exact(f, marks.data(), 4 * marks.size()) || !sq::read_exact(f, &n, 8))
      sq::fi::die("truncated keypoint-core stimulus");
    layer.resize(n);
    if (!sq::read_exact(f, layer.data(), 8 * n)) sq::fi::die("truncated keypoint-core stimulus");
    fclose(f);
    if (!marks.empty() && (w != SQ_W || h != SQ_H))
      sq::fi::die("stimulus of %ux%u for a %ux%u build", w, h, SQ_W, SQ_H);
    rowb = sq::clog2(h);
    colb = sq::clog2(w);
    drive(0);  // idle inputs through the reset: no beat, no SOF
    sq::reset(top.get(), 4);
  }

  // The core's inputs of one stimulus cycle of marks `m` (its beats are the next ones).
  void drive(uint32_t m) {
    auto* g = top->l_gauss_i.data();
    auto* d = top->l_dog_i.data();
    auto* r = top->l_row_i.data();
    auto* k = top->l_col_i.data();
    for (int s = 0; s < kStreams; ++s) {
      if (!(m >> s & 1)) continue;
      const uint64_t b = layer[next++];
      const int i = s % 6;
      set_bits(g, s * 12, 12, b & 0xFFF);
      if (i) set_bits(d, ((s / 6) * 5 + i - 1) * 13, 13, (b >> 12) & 0x1FFF);
      set_bits(r, s * rowb, rowb, (b >> 25) & 0x7FF);
      set_bits(k, s * colb, colb, (b >> 36) & 0x7FF);
    }
    top->l_valid_i = m & 0xFFFFFF;
    top->err_sof_i = (m & kErr) != 0;
    top->sof_i = (m & kSof) != 0;
    top->sof_frame_count_i = nsof;
    top->sof_block_id_i = static_cast<uint16_t>(nsof + 1);
    top->eof_i = (m & kEof) != 0;
    top->eof_flags_i = 0;
    top->contrast_i = contrast;
    top->kp_ready_i = 1;
    if (m & kSof) ++nsof;
  }

  void status(uint32_t* out) const {
    for (int k = 0; k < 4; ++k) {
      out[k] = top->dropped_o[k];
      out[4 + k] = top->lost_o[k];
      out[8 + k] = static_cast<uint32_t>(top->det_overflow_o >> (16 * k) & 0xFFFF);
    }
  }

  // One clock cycle; true when the workload is complete.
  bool step() {
    drive(cycle < marks.size() ? marks[cycle] : 0);
    top->clk_i = 0;
    top->eval();
    record_accesses();
    bool moved = false;
    if (top->kp_valid_o) {
      Beat b{static_cast<uint32_t>(cycle), top->kp_kind_o, 0, top->kp_score_o, {}, {}};
      memcpy(b.data, top->kp_data_o.data(), sizeof b.data);
      status(b.status);
      if (golden && !out_diff) {
        const size_t n = beats.size();
        if (n >= golden->beats.size() || !(golden->beats[n] == b)) out_diff = true;
      }
      beats.push_back(b);
      moved = true;
    }
    for (int k = 0; k < 4; ++k) {
      moved = moved || busy[k] != top->busy_o[k];
      busy[k] = top->busy_o[k];
    }
    top->clk_i = 1;
    top->eval();
    quiet = moved ? 0 : quiet + 1;
    ++cycle;
    return cycle >= marks.size() && quiet >= kQuiet;
  }

  void settle() { Vsift_core___024root___eval_settle(top->rootp); }

  uint64_t state_hash(bool skip_rams = false) const {
    return sq::fi::mix(hash_sites(0x5173'6674'7369'6674ULL, false, skip_rams), next, nsof,
                       std::min(quiet, kQuiet));
  }

  // ---- The golden run ----

  void checkpoint(Golden& g) {
    g.checkpoints.push_back({cycle, state_hash(), state_hash(true), beats.size()});
    g.snap_bytes = sq::fi::snapshot(sites, g.snaps);
  }

  int finish_golden(Golden& g, const char* path, const char*) {
    g.beats = beats;
    status(g.status);
    const uint64_t hdr[8] = {g.cycles,       g.final_hash,      g.interval,
                             g.snap_bytes,   g.accesses.size(), g.checkpoints.size(),
                             g.beats.size(), g.snaps.size()};
    {
      sq::fi::GoldenWriter out(path, "SQFISG01", hdr, 8);
      out.put(g.accesses);
      out.put(g.checkpoints);
      out.put(g.beats);
      out.put(std::vector<uint32_t>(g.status, g.status + kStatus));
      out.put(g.snaps);
    }
    printf("golden cycles=%llu beats=%zu accesses=%zu sites=%zu\n",
           static_cast<unsigned long long>(g.cycles), g.beats.size(), g.accesses.size(),
           sites.size());
    return 0;
  }

  static Golden read_golden(const char* path) {
    uint64_t hdr[8];
    sq::fi::GoldenReader r(path, "SQFISG01", hdr, 8, "keypoint-core ");
    Golden g;
    g.from_header(hdr);
    g.snap_bytes = hdr[3];
    r.take(g.accesses, hdr[4]);
    r.take(g.checkpoints, hdr[5]);
    r.take(g.beats, hdr[6]);
    r.get(g.status, sizeof g.status);
    r.take(g.snaps, hdr[7]);
    r.done();
    return g;
  }

  // ---- Injection ----

  void prepare(const Golden&, const char* work_dir) { work = work_dir; }

  sq::fi::Tails tails(const Golden&) const { return {" 1 1 1 0", " 1 0 1 0", ""}; }

  void watch(const Golden& g) { golden = &g; }

  std::string at_checkpoint(const Golden& g, const WordAccess& wa, size_t k,
                            const sq::fi::Fault& ft) {
    const Checkpoint& cp = g.checkpoints[k];
    char d = cp.hash == state_hash() ? 'C' : 0;
    if (!d && cp.hash_nr == state_hash(true))
      d = wa.verdict_snapshot(cycle, g.snaps.data() + k * g.snap_bytes);
    if (!d) return "";
    if (!out_diff && beats.size() == cp.nbeats)
      return std::string(1, d) + " " + std::to_string(cycle);
    // From here the run is the golden run's: its remaining beats and counters.
    beats.insert(beats.end(), g.beats.begin() + static_cast<ptrdiff_t>(cp.nbeats), g.beats.end());
    cycle = g.cycles;
    return judge(g, ft, d == 'C', true, g.status);
  }

  std::string result(const Golden& g, const sq::fi::Fault& ft) {
    uint32_t now[kStatus];
    status(now);
    return judge(g, ft, state_hash() == g.final_hash, false, now);
  }

  // out_eq: every beat and the final counters as the golden run's; else the
  // beats and counters go to WORK/kp-ID.bin for the judge.
  std::string judge(const Golden& g, const sq::fi::Fault& ft, bool state_eq, bool early,
                    const uint32_t* final_status) const {
    bool out_eq =
        beats.size() == g.beats.size() && !memcmp(final_status, g.status, sizeof g.status);
    for (size_t n = 0; out_eq && n < beats.size(); ++n) out_eq = beats[n] == g.beats[n];
    if (!out_eq) {
      const std::string path = std::string(work) + "/kp-" + std::to_string(ft.id) + ".bin";
      FILE* f = fopen(path.c_str(), "wb");
      if (!f) sq::fi::die("cannot write the keypoint file");
      sq::put64(f, beats.size());
      fwrite(beats.data(), sizeof(Beat), beats.size(), f);
      fwrite(final_status, 4, kStatus, f);
      fclose(f);
    }
    char head[96];
    snprintf(head, sizeof head, "D %llu %d %d %d %d", static_cast<unsigned long long>(cycle),
             out_eq, state_eq, early, !out_eq);
    return head;
  }
};

}  // namespace

int main(int argc, char** argv) { return sq::fi::run<Bench>(argc, argv); }
