// Fault-injection harness of match_top: the matching core's adapter on the
// fault-injection core (fi_core.h: the scheme, the modes and the sites file).
//
// golden STIM SITES GOLDEN K
//   GOLDEN ("SQGOLD03"): total cycles, every output byte, the register dump,
//   the final state hash and, every K cycles, a checkpoint (cycle, state
//   hashes, output bytes so far, the RAM words' hashes).
// inject STIM SITES GOLDEN FAULTS MAX_CYCLES CONVERGE COUNTERS
//   COUNTERS: register-dump indices of the correction counters, "i,j" or "-".
//   One line per fault on stdout:
//     R id status cycles out_eq regs_eq state_eq early reg0 reg1 ...
//   Classification is the Python side's (fault_injection/classify.py).
//
// The workload replay is the one of dut/match/dv/harness/match_top_tb.cpp
// (same stimulus file and backpressure generator, both from its
// sq_stimulus.h, and the same completion rule),
// so a golden run here and a harness run there see the same cycles.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "Vmatch_top.h"
#include "Vmatch_top___024root.h"
#include "fi_core.h"
#include "sq_stimulus.h"

// Verilator's settle region of the model (Vmatch_top.cpp calls it once at
// time zero; it is not in the public header).
void Vmatch_top___024root___eval_settle(Vmatch_top___024root* vlSelf);

namespace {

using sq::fi::WordAccess;

constexpr uint64_t kQuietCycles = 64;
constexpr uint32_t kLastReg = 0x7C;  // REQ-REG-1: the dump covers every register

// A checkpoint hashes the state twice: whole, and without the correction
// counters.  A faulty run whose state equals the golden one but for those
// counters has the golden run's future with the counters offset (they count
// events and feed nothing but the register port), so it is decided there:
// detected and corrected.
// It also hashes the state without the traced RAMs (with and without the
// counters) and every RAM word on its own: a run whose other state equals
// the golden one and whose differing words are all dead (next accessed by a
// write) or frozen (never accessed again) in the golden trace has the
// golden run's future but for those words.
struct Checkpoint {
  uint64_t cycle, hash, hash_nc, hash_nr, hash_nr_nc, out_len;
};

struct Golden : sq::fi::GoldenBase {
  std::vector<uint16_t> out;  // every accepted output byte, bit 8 = tlast
  std::vector<uint32_t> regs;
  std::vector<Checkpoint> checkpoints;
  std::vector<uint64_t> words;  // word_hashes at every checkpoint, checkpoint-major
  uint64_t words_per_checkpoint = 0;
};

// " out_eq regs_eq state_eq early reg0 reg1 ...".
std::string fields(bool out_eq, bool regs_eq, bool state_eq, bool early,
                   const std::vector<uint32_t>& regs) {
  std::string s;
  for (bool v : {out_eq, regs_eq, state_eq, early}) s += v ? " 1" : " 0";
  for (uint32_t r : regs) s += " " + std::to_string(r);
  return s;
}

struct Bench : sq::fi::Bench<Vmatch_top> {
  static constexpr const char* kName = "fi_tb";
  static constexpr const char* kTop = "match_top";
  static constexpr bool kRings = false, kUnaccessedRamRead = true;
  static constexpr const char *kGoldenUsage = "", *kInjectUsage = " COUNTERS";
  static constexpr int kInjectArgs = 8;
  using Golden = ::Golden;

  std::vector<sq::Op> ops;
  uint32_t stall = 0;
  sq::Rng rng{};
  uint64_t quiet = 0;
  size_t pc = 0;
  uint32_t wait = 0;
  bool in_reset = false, beat_pending = false;
  std::vector<uint16_t> out;  // every accepted output byte, bit 8 = tlast
  // Comparison against the golden output, when one is given.
  const std::vector<uint16_t>* golden_out = nullptr;
  bool out_diff = false;
  std::vector<uint32_t> counter_regs;  // register-dump indices of the correction counters

  explicit Bench(const char* stim) {
    uint32_t seed = 0;
    uint8_t bad_code = 0;
    sq::fi::die_on(sq::load_stimulus(stim, &ops, &seed, &stall, &bad_code), "stimulus");
    rng = sq::stall_rng(seed);
    top->clk_i = 0;
    top->rst_ni = 0;
    top->eval();
    top->rst_ni = 1;
    top->eval();
  }

  // One clock cycle; true when the workload is complete.
  bool step() {
    sq::drive_inputs(top.get(), ops, rng, stall, pc, wait, in_reset, beat_pending);
    top->eval();
    record_accesses();
    const bool kp_fire = top->kp_valid_i && top->kp_ready_o && !in_reset;
    const bool eth_fire = top->eth_tvalid_o && top->eth_tready_i && !in_reset;
    const uint16_t v = static_cast<uint16_t>(top->eth_tdata_o | (top->eth_tlast_o ? 0x100 : 0));
    top->clk_i = 1;
    top->eval();
    ++cycle;
    if (kp_fire) {
      beat_pending = false;
      ++pc;
    }
    if (eth_fire) {
      if (golden_out && !out_diff &&
          (out.size() >= golden_out->size() || (*golden_out)[out.size()] != v))
        out_diff = true;
      out.push_back(v);
      quiet = 0;
    } else {
      ++quiet;
    }
    if (wait > 0 && --wait == 0) in_reset = false;
    const bool core_idle = (top->reg_rdata_o & 0x5u) == 0;
    return pc >= ops.size() && !beat_pending && wait == 0 && quiet >= kQuietCycles && core_idle;
  }

  void settle() { Vmatch_top___024root___eval_settle(top->rootp); }

  // skip_counters: leave out the correction counters; skip_rams: leave out
  // the traced RAMs (hashed word by word instead, see word_hashes).
  uint64_t state_hash(bool skip_counters = false, bool skip_rams = false) const {
    // The sites, then the bench's own state: it decides the DUT's future inputs.
    return sq::fi::mix(hash_sites(0x5173'6674'7175'616CULL, skip_counters, skip_rams), pc, wait,
                       (uint64_t(in_reset) << 1) | beat_pending, rng.s,
                       std::min(quiet, kQuietCycles));
  }

  std::vector<uint32_t> dump_registers() {
    std::vector<uint32_t> regs;
    top->kp_valid_i = 0;
    for (uint32_t addr = 0; addr <= kLastReg; addr += 4) {
      top->clk_i = 0;
      top->reg_we_i = 0;
      top->reg_addr_i = addr;
      top->eval();
      top->clk_i = 1;
      top->eval();
      regs.push_back(top->reg_rdata_o);
    }
    return regs;
  }

  // ---- The golden run ----

  void checkpoint(Golden& g) {
    g.checkpoints.push_back({cycle, state_hash(), state_hash(true), state_hash(false, true),
                             state_hash(true, true), out.size()});
    g.words_per_checkpoint = sq::fi::word_hashes(sites, g.words);
  }

  int finish_golden(Golden& g, const char* path, const char*) {
    g.out = out;
    g.regs = dump_registers();
    const uint64_t hdr[9] = {g.cycles,          g.final_hash,   g.interval,
                             g.out.size(),      g.regs.size(),  g.checkpoints.size(),
                             g.accesses.size(), g.words.size(), g.words_per_checkpoint};
    {
      sq::fi::GoldenWriter w(path, "SQGOLD03", hdr, 9);
      w.put(g.out);
      w.put(g.regs);
      w.put(g.checkpoints);
      w.put(g.accesses);
      w.put(g.words);
    }
    printf("golden cycles=%llu out_bytes=%zu sites=%zu\n",
           static_cast<unsigned long long>(g.cycles), g.out.size(), sites.size());
    return 0;
  }

  static Golden read_golden(const char* path) {
    uint64_t hdr[9];
    sq::fi::GoldenReader r(path, "SQGOLD03", hdr, 9, "");
    Golden g;
    g.from_header(hdr);
    g.words_per_checkpoint = hdr[8];
    r.take(g.out, hdr[3]);
    r.take(g.regs, hdr[4]);
    r.take(g.checkpoints, hdr[5]);
    r.take(g.accesses, hdr[6]);
    r.take(g.words, hdr[7]);
    r.done();
    return g;
  }

  // ---- Injection ----

  void prepare(const Golden&, const char* counters) {
    std::string list = counters ? counters : "";
    for (char* t = strtok(list.data(), ","); t; t = strtok(nullptr, ","))
      if (*t != '-') counter_regs.push_back(static_cast<uint32_t>(strtoul(t, nullptr, 10)));
  }

  sq::fi::Tails tails(const Golden& g) const {
    return {fields(true, true, true, true, g.regs), fields(true, true, false, true, g.regs),
            fields(false, false, false, false, {})};
  }

  void watch(const Golden& g) {
    golden_out = &g.out;
    out_diff = out.size() > g.out.size();
  }

  // At checkpoint k: can the rest of the run be told from the golden run?
  // 'C' masked, 'L' latent, 'K' corrected, 'S' silent corruption (REQ-FI-5).
  char decide(const Golden& g, const WordAccess& wa, size_t k) const {
    const Checkpoint& cp = g.checkpoints[k];
    if (!out_diff && cp.out_len != out.size()) return 0;
    if (!out_diff && cp.hash == state_hash()) return 'C';
    if (cp.hash_nr_nc != state_hash(true, true)) return 0;
    // The rest equals the golden state: look at the RAM words that differ.
    const char rams = wa.verdict_hashes(cycle, g.words.data() + k * g.words_per_checkpoint);
    if (!rams) return 0;  // the difference is read again: run on
    if (out_diff) return 'S';
    if (cp.hash_nr != state_hash(false, true)) return 'K';
    return rams;
  }

  std::string at_checkpoint(const Golden& g, const WordAccess& wa, size_t k, const sq::fi::Fault&) {
    const char d = decide(g, wa, k);
    const std::string at = std::to_string(cycle);
    if (d == 'S') return "D " + at + fields(false, true, false, true, g.regs);
    if (d == 'K') {
      // The golden run's final registers with the correction counters as
      // far as they got: they count no more events than the golden run's.
      const std::vector<uint32_t> now = dump_registers();
      std::vector<uint32_t> regs = g.regs;
      for (uint32_t i : counter_regs)
        if (i < regs.size() && i < now.size()) regs[i] = g.regs[i] + now[i];
      return "D " + at + fields(true, false, false, true, regs);
    }
    return d ? std::string(1, d) + " " + at : "";
  }

  std::string result(const Golden& g, const sq::fi::Fault&) {
    const bool out_eq = !out_diff && out.size() == g.out.size();
    const bool state_eq = state_hash() == g.final_hash;
    const std::vector<uint32_t> regs = dump_registers();
    return "D " + std::to_string(cycle) + fields(out_eq, regs == g.regs, state_eq, false, regs);
  }
};

}  // namespace

int main(int argc, char** argv) { return sq::fi::run<Bench>(argc, argv); }
