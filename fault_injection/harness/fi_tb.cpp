// Fault-injection harness of match_top: many injections per process, no
// recompilation per fault.
//
// The model is built once per variant with exactly the fault sites writable
// (a Verilator control file generated from the site table makes them public, read-only to
// Verilator's optimiser), and the sites are reached through Verilator's symbol table
// (VerilatedScope / VerilatedVar): the raw storage of each variable, so a flip is a
// read-modify-write of one bit and a state hash is a pass over a few hundred kilobytes.
//
// golden STIM SITES GOLDEN K
//   Runs the workload fault-free and writes GOLDEN: total cycles, every
//   output byte, the register dump, the final state hash and, every K
//   cycles, a checkpoint (cycle, state hash, output bytes so far).
// inject STIM SITES GOLDEN FAULTS MAX_CYCLES CONVERGE
//   FAULTS: one fault a line, "id site word bit[,bit...] cycle", sorted by
//   cycle.  The process replays the workload once; at each fault's cycle it
//   forks, the child flips the bits and runs on, and the parent waits for it
//   and goes on to the next fault.  A child ends at completion, at
//   MAX_CYCLES (hang), or (CONVERGE=1) at the first checkpoint where its
//   state hash and outputs so far equal the golden run's, since from there
//   on the two runs are the same machine in the same state.  One line per
//   fault goes to stdout as soon as it is known:
//     R id status cycles out_eq regs_eq state_eq early reg0 reg1 ...
//   status: done | hang | crash:SIGNAL | exit:CODE.  Classification is the
//   Python side's (fault_injection/classify.py).
//
// The workload replay is the one of dut/match/dv/harness/match_top_tb.cpp
// (same stimulus file and backpressure generator, both from its
// sq_stimulus.h, and the same completion rule),
// so a golden run here and a harness run there see the same cycles.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "Vmatch_top.h"
#include "Vmatch_top___024root.h"
#include "sq_stimulus.h"
#include "verilated.h"
#include "verilated_syms.h"

// Verilator's settle region of the model (Vmatch_top.cpp calls it once at
// time zero; it is not in the public header).
void Vmatch_top___024root___eval_settle(Vmatch_top___024root* vlSelf);

namespace {

constexpr uint64_t kQuietCycles = 64;
constexpr uint32_t kLastReg = 0x7C;  // REQ-REG-1: the dump covers every register

[[noreturn]] void die(const char* what) {
  fprintf(stderr, "fi_tb: %s\n", what);
  exit(2);
}

// ---- Stimulus (format of match_top_tb.cpp, reader in sq_stimulus.h) --------

using sq::Op;
using sq::read_exact;

std::vector<Op> load_stimulus(const char* path, uint32_t* seed, uint32_t* stall) {
  std::vector<Op> ops;
  uint8_t bad_code = 0;
  switch (sq::load_stimulus(path, &ops, seed, stall, &bad_code)) {
    case sq::StimulusError::kNone: break;
    case sq::StimulusError::kOpen: die("cannot open the stimulus file");
    case sq::StimulusError::kNotStimulus: die("not a stimulus file");
    case sq::StimulusError::kMalformedOp: die("malformed stimulus op");
  }
  return ops;
}

// ---- Sites -------------------------------------------------------------------

struct Site {
  std::string path;
  uint32_t width = 0, depth = 0;
  uint8_t* data = nullptr;      // element 0 of the variable
  std::vector<uint8_t*> alias;  // the same net under other names (port connections)
  uint32_t ent = 0;             // bytes per element
  size_t bytes = 0;             // bytes of the whole variable
  bool counter = false;         // a correction counter (ECC_CORRECTED, TMR_MISMATCH)
  // A RAM (match_bank_ram) site: its ports, for the golden access trace.
  const VerilatedVar *we = nullptr, *re = nullptr, *waddr = nullptr, *raddr = nullptr;
};

uint32_t read_small(const VerilatedVar* v) {
  uint32_t x = 0;
  memcpy(&x, v->datap(), v->entSize() < 4 ? v->entSize() : 4);
  return v->entBits() >= 32 ? x : x & ((1u << v->entBits()) - 1u);
}

const VerilatedVar* find_var(VerilatedContext* ctx, const std::string& path) {
  const size_t dot = path.rfind('.');
  const std::string var = dot == std::string::npos ? path : path.substr(dot + 1);
  const std::string scope = dot == std::string::npos ? std::string("TOP.match_top")
                                                     : "TOP.match_top." + path.substr(0, dot);
  const VerilatedScope* sc = ctx->scopeFind(scope.c_str());
  const VerilatedVar* vp = sc ? sc->varFind(var.c_str()) : nullptr;
  if (!vp && dot == std::string::npos) {  // a port of the top module
    sc = ctx->scopeFind("TOP");
    vp = sc ? sc->varFind(var.c_str()) : nullptr;
  }
  return vp;
}

size_t dot_pos(const std::string& p) { return p.rfind('.'); }

// Sites file: "path width depth flags [alias ...]" a line; flags "-" or
// "c" (a correction counter, see Checkpoint).  Verilator keeps one
// name of a net as its storage and the others as copies that the settle
// region recomputes, so a flip goes to every name of the net: the storage
// takes it and the copies follow.
std::vector<Site> load_sites(const char* path, VerilatedContext* ctx) {
  FILE* f = fopen(path, "r");
  if (!f) die("cannot open the site file");
  std::vector<Site> sites;
  static char line[1 << 16];
  while (fgets(line, sizeof line, f)) {
    char* tok = strtok(line, " \n");
    if (!tok) continue;
    Site s;
    s.path = tok;
    const char* w = strtok(nullptr, " \n");
    const char* d = strtok(nullptr, " \n");
    const char* flags = strtok(nullptr, " \n");
    if (!w || !d || !flags) die("malformed site file");
    s.counter = strchr(flags, 'c') != nullptr;
    s.width = static_cast<uint32_t>(strtoul(w, nullptr, 10));
    s.depth = static_cast<uint32_t>(strtoul(d, nullptr, 10));
    const VerilatedVar* vp = find_var(ctx, s.path);
    if (!vp) {
      fprintf(stderr, "fi_tb: site %s is not visible in the model\n", s.path.c_str());
      exit(2);
    }
    const uint32_t depth = vp->udims() == 0 ? 1u : static_cast<uint32_t>(vp->elements(1));
    if (vp->entBits() != s.width || depth != s.depth) {
      fprintf(stderr, "fi_tb: site %s is %u x %u in the model, %u x %u in the site table\n",
              s.path.c_str(), vp->entBits(), depth, s.width, s.depth);
      exit(2);
    }
    s.data = static_cast<uint8_t*>(vp->datap());
    s.ent = vp->entSize();
    s.bytes = vp->totalSize();
    if (depth > 1 && dot_pos(s.path) != std::string::npos) {
      const std::string scope = s.path.substr(0, dot_pos(s.path));
      s.we = find_var(ctx, scope + ".we_i");
      s.re = find_var(ctx, scope + ".re_i");
      s.waddr = find_var(ctx, scope + ".waddr_i");
      s.raddr = find_var(ctx, scope + ".raddr_i");
      if (!(s.we && s.re && s.waddr && s.raddr)) s.we = s.re = s.waddr = s.raddr = nullptr;
    }
    while (const char* a = strtok(nullptr, " \n")) {
      const VerilatedVar* ap = find_var(ctx, a);
      if (ap && ap->totalSize() == s.bytes && ap->entBits() == s.width)
        s.alias.push_back(static_cast<uint8_t*>(ap->datap()));
    }
    sites.push_back(s);
  }
  fclose(f);
  return sites;
}

uint64_t mix(uint64_t h, uint64_t v) {
  h ^= v + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
  return h * 0xFF51AFD7ED558CCDULL;
}

uint64_t hash_bytes(uint64_t h, const uint8_t* p, size_t n) {
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    uint64_t v;
    memcpy(&v, p + i, 8);
    h = mix(h, v);
  }
  uint64_t tail = 0;
  memcpy(&tail, p + i, n - i);
  return mix(h, tail ^ (n - i));
}

// ---- The bench: DUT, stimulus replay, output capture ------------------------

struct Bench {
  std::unique_ptr<VerilatedContext> ctx;
  std::unique_ptr<Vmatch_top> top;
  std::vector<Op> ops;
  uint32_t stall = 0;
  sq::Rng rng{};
  uint64_t cycle = 0, quiet = 0;
  size_t pc = 0;
  uint32_t wait = 0;
  bool in_reset = false, beat_pending = false;
  std::vector<uint16_t> out;  // every accepted output byte, bit 8 = tlast
  // Comparison against the golden output, when one is given.
  const std::vector<uint16_t>* golden_out = nullptr;
  bool out_diff = false;
  // Golden run only: every RAM access, (posedge << 1 | is_write, word) per site.
  std::vector<std::pair<uint32_t, std::vector<std::pair<uint64_t, uint32_t>>>>* trace = nullptr;
  const std::vector<Site>* trace_sites = nullptr;

  Bench(const char* stim_path) : ctx(new VerilatedContext), top(new Vmatch_top(ctx.get())) {
    uint32_t seed = 0;
    ops = load_stimulus(stim_path, &seed, &stall);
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
    if (trace) record_accesses();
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

  // RAM ports as the coming edge samples them; a read and a write of one
  // word at one edge read the old word (read-first), so the read sorts first.
  void record_accesses() {
    for (auto& [idx, ev] : *trace) {
      const Site& s = (*trace_sites)[idx];
      const uint64_t edge = (cycle + 1) << 1;
      if (read_small(s.re)) ev.emplace_back(edge, read_small(s.raddr));
      if (read_small(s.we)) ev.emplace_back(edge | 1, read_small(s.waddr));
    }
  }

  // skip_counters: leave out the correction counters; skip_rams: leave out
  // the traced RAMs (hashed word by word instead, see word_hashes).
  uint64_t state_hash(const std::vector<Site>& sites, bool skip_counters = false,
                      bool skip_rams = false) const {
    uint64_t h = 0x5173'6674'7175'616CULL;
    for (const Site& s : sites)
      if (!(skip_counters && s.counter) && !(skip_rams && s.we)) h = hash_bytes(h, s.data, s.bytes);
    // The bench's own state decides the DUT's future inputs.
    h = mix(h, pc);
    h = mix(h, wait);
    h = mix(h, (uint64_t(in_reset) << 1) | beat_pending);
    h = mix(h, rng.s);
    h = mix(h, quiet < kQuietCycles ? quiet : kQuietCycles);
    return h;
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
};

// ---- Golden file -------------------------------------------------------------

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

// Per-word hashes of every traced RAM, in site order.
void word_hashes(const std::vector<Site>& sites, std::vector<uint64_t>& out) {
  for (const Site& s : sites)
    if (s.we)
      for (uint32_t w = 0; w < s.depth; ++w)
        out.push_back(hash_bytes(w, s.data + size_t(w) * s.ent, s.ent));
}

struct Access {
  uint64_t key;  // posedge << 1 | is_write
  uint32_t site, word;
};

struct Golden {
  uint64_t cycles = 0, final_hash = 0, interval = 0;
  std::vector<uint16_t> out;
  std::vector<uint32_t> regs;
  std::vector<Checkpoint> checkpoints;
  std::vector<Access> accesses;  // every RAM access of the run, in order
  std::vector<uint64_t> words;   // word_hashes at every checkpoint, checkpoint-major
  uint64_t words_per_checkpoint = 0;
};

void write_golden(const char* path, const Golden& g) {
  FILE* f = fopen(path, "wb");
  if (!f) die("cannot write the golden file");
  const uint64_t hdr[9] = {g.cycles,          g.final_hash,   g.interval,
                           g.out.size(),      g.regs.size(),  g.checkpoints.size(),
                           g.accesses.size(), g.words.size(), g.words_per_checkpoint};
  fwrite("SQGOLD03", 1, 8, f);
  fwrite(hdr, 8, 9, f);
  fwrite(g.out.data(), 2, g.out.size(), f);
  fwrite(g.regs.data(), 4, g.regs.size(), f);
  fwrite(g.checkpoints.data(), sizeof(Checkpoint), g.checkpoints.size(), f);
  fwrite(g.accesses.data(), sizeof(Access), g.accesses.size(), f);
  fwrite(g.words.data(), 8, g.words.size(), f);
  fclose(f);
}

Golden read_golden(const char* path) {
  FILE* f = fopen(path, "rb");
  if (!f) die("cannot open the golden file");
  char magic[8];
  uint64_t hdr[9];
  if (!read_exact(f, magic, 8) || memcmp(magic, "SQGOLD03", 8) != 0 || !read_exact(f, hdr, 72))
    die("not a golden file");
  Golden g;
  g.cycles = hdr[0];
  g.final_hash = hdr[1];
  g.interval = hdr[2];
  g.out.resize(hdr[3]);
  g.regs.resize(hdr[4]);
  g.checkpoints.resize(hdr[5]);
  g.accesses.resize(hdr[6]);
  g.words.resize(hdr[7]);
  g.words_per_checkpoint = hdr[8];
  if (!read_exact(f, g.out.data(), 2 * g.out.size()) ||
      !read_exact(f, g.regs.data(), 4 * g.regs.size()) ||
      !read_exact(f, g.checkpoints.data(), sizeof(Checkpoint) * g.checkpoints.size()) ||
      !read_exact(f, g.accesses.data(), sizeof(Access) * g.accesses.size()) ||
      !read_exact(f, g.words.data(), 8 * g.words.size()))
    die("truncated golden file");
  fclose(f);
  return g;
}

int run_golden(const char* stim, const char* sites_path, const char* out, uint64_t interval) {
  Bench b(stim);
  const std::vector<Site> sites = load_sites(sites_path, b.ctx.get());
  Golden g;
  g.interval = interval;
  std::vector<std::pair<uint32_t, std::vector<std::pair<uint64_t, uint32_t>>>> trace;
  for (uint32_t i = 0; i < sites.size(); ++i)
    if (sites[i].we) trace.push_back({i, {}});
  b.trace = &trace;
  b.trace_sites = &sites;
  const uint64_t limit = 4000000000ULL;
  for (;;) {
    const bool done = b.step();
    if (b.cycle % interval == 0) {
      g.checkpoints.push_back({b.cycle, b.state_hash(sites), b.state_hash(sites, true),
                               b.state_hash(sites, false, true), b.state_hash(sites, true, true),
                               b.out.size()});
      const size_t before = g.words.size();
      word_hashes(sites, g.words);
      g.words_per_checkpoint = g.words.size() - before;
    }
    if (done) break;
    if (b.cycle >= limit) die("the golden run does not complete");
  }
  g.cycles = b.cycle;
  g.final_hash = b.state_hash(sites);
  b.trace = nullptr;
  for (auto& [idx, ev] : trace)
    for (auto& [key, word] : ev) g.accesses.push_back({key, idx, word});
  g.out = b.out;
  g.regs = b.dump_registers();
  write_golden(out, g);
  printf("golden cycles=%llu out_bytes=%zu sites=%zu\n", static_cast<unsigned long long>(g.cycles),
         g.out.size(), sites.size());
  return 0;
}

// ---- Injection -----------------------------------------------------------------

struct Fault {
  uint64_t id;
  uint32_t site, word;
  std::vector<uint32_t> bits;
  uint64_t cycle;
};

std::vector<Fault> load_faults(const char* path, const std::vector<Site>& sites) {
  FILE* f = fopen(path, "r");
  if (!f) die("cannot open the fault file");
  std::vector<Fault> faults;
  unsigned long long id, cyc;
  unsigned site, word;
  char bits[4096];
  while (fscanf(f, "%llu %u %u %4095s %llu", &id, &site, &word, bits, &cyc) == 5) {
    Fault ft{id, site, word, {}, cyc};
    if (site >= sites.size() || word >= sites[site].depth) die("fault outside its site");
    for (char* t = strtok(bits, ","); t; t = strtok(nullptr, ",")) {
      const uint32_t bit = static_cast<uint32_t>(strtoul(t, nullptr, 10));
      if (bit >= sites[site].width) die("fault bit outside its word");
      ft.bits.push_back(bit);
    }
    if (!faults.empty() && cyc < faults.back().cycle) die("faults not sorted by cycle");
    faults.push_back(ft);
  }
  fclose(f);
  return faults;
}

void flip(const Site& s, uint32_t word, uint32_t bit) {
  // Verilator stores every packed value little-endian from bit 0 (CData to
  // QData, and VlWide's 32-bit words lowest first), elements back to back.
  const size_t at = static_cast<size_t>(word) * s.ent + bit / 8;
  const uint8_t mask = static_cast<uint8_t>(1u << (bit % 8));
  s.data[at] ^= mask;
  for (uint8_t* a : s.alias) a[at] ^= mask;
}

void report(const Fault& ft, const char* status, uint64_t cycles, bool out_eq, bool regs_eq,
            bool state_eq, bool early, const std::vector<uint32_t>& regs) {
  printf("R %llu %s %llu %d %d %d %d", static_cast<unsigned long long>(ft.id), status,
         static_cast<unsigned long long>(cycles), out_eq, regs_eq, state_eq, early);
  for (uint32_t r : regs) printf(" %u", r);
  printf("\n");
  fflush(stdout);
}

// Settle every combinational signal on the struck state.  The sites are
// public read-only (public_flat_rw would put all logic downstream of them in
// Verilator's input-combinational region, evaluated at every eval(): three
// times slower), so nothing re-evaluates after a write to their storage;
// the settle region Verilator runs at time zero recomputes all
// combinational logic from the current state, flops untouched.
void settle(Bench& b) { Vmatch_top___024root___eval_settle(b.top->rootp); }

using WordAccess = std::vector<std::vector<std::vector<uint64_t>>>;  // site -> word -> keys

// The golden run's next access of a RAM word after `cycle` edges:
// 'R' read, 'W' write, 'N' none.
char next_access(const WordAccess& wa, uint32_t site, uint32_t word, uint64_t cycle) {
  const std::vector<uint64_t>& keys = wa[site][word];
  const auto it = std::lower_bound(keys.begin(), keys.end(), (cycle + 1) << 1);
  return it == keys.end() ? 'N' : (*it & 1) ? 'W' : 'R';
}

// At checkpoint k: can the rest of the run be told from the golden run?
// Returns 0 (no), or the decision: 'C' masked, 'L' latent, 'K' corrected,
// 'S' silent corruption (REQ-FI-5).
char decide(const Bench& b, const std::vector<Site>& sites, const Golden& g, const WordAccess& wa,
            size_t k) {
  const Checkpoint& cp = g.checkpoints[k];
  if (!b.out_diff && cp.out_len != b.out.size()) return 0;
  if (!b.out_diff && cp.hash == b.state_hash(sites)) return 'C';
  if (cp.hash_nr_nc != b.state_hash(sites, true, true)) return 0;
  // The rest equals the golden state: look at the RAM words that differ.
  const uint64_t* gw = g.words.data() + k * g.words_per_checkpoint;
  bool frozen = false;
  size_t i = 0;
  for (uint32_t si = 0; si < sites.size(); ++si) {
    const Site& s = sites[si];
    if (!s.we) continue;
    for (uint32_t w = 0; w < s.depth; ++w, ++i) {
      if (hash_bytes(w, s.data + size_t(w) * s.ent, s.ent) == gw[i]) continue;
      const char next = wa[si].empty() ? 'R' : next_access(wa, si, w, b.cycle);
      if (next == 'R') return 0;  // the difference is read again: run on
      frozen |= next == 'N';
    }
  }
  if (b.out_diff) return 'S';
  if (cp.hash_nr != b.state_hash(sites, false, true)) return 'K';
  return frozen ? 'L' : 'C';
}

// The child: flip, run on, compare.  Its result goes up a pipe.
[[noreturn]] void child(Bench& b, const std::vector<Site>& sites, const Golden& g,
                        const WordAccess& wa, const Fault& ft, uint64_t max_cycles, bool converge,
                        int fd) {
  const int devnull = open("/dev/null", O_WRONLY);
  if (devnull >= 0) dup2(devnull, 2);  // a fatal assertion's message is the parent's to summarise
  for (uint32_t bit : ft.bits) flip(sites[ft.site], ft.word, bit);
  settle(b);
  b.golden_out = &g.out;
  b.out_diff = b.out.size() > g.out.size();
  auto send = [&](const std::string& msg) {
    if (write(fd, msg.c_str(), msg.size() + 1) < 0) _exit(4);
    _exit(0);
  };
  for (;;) {
    const bool done = b.step();
    if (converge && b.cycle % g.interval == 0) {
      const size_t k = b.cycle / g.interval - 1;
      const char d = k < g.checkpoints.size() ? decide(b, sites, g, wa, k) : 0;
      if (d == 'K') {
        std::string msg = "K " + std::to_string(b.cycle);
        for (uint32_t r : b.dump_registers()) msg += " " + std::to_string(r);
        send(msg);
      }
      if (d) send(std::string(1, d) + " " + std::to_string(b.cycle));
    }
    if (done) break;
    if (b.cycle >= max_cycles) send("H " + std::to_string(b.cycle));
  }
  const bool out_eq = !b.out_diff && b.out.size() == g.out.size();
  const bool state_eq = b.state_hash(sites) == g.final_hash;
  std::string msg = "D " + std::to_string(b.cycle) + " " + std::to_string(out_eq) + " " +
                    std::to_string(state_eq);
  for (uint32_t r : b.dump_registers()) msg += " " + std::to_string(r);
  send(msg);
}

// Which sites a flip reaches.  A site whose every name Verilator keeps as a
// copy (its storage is an internal temporary, e.g. a port-type conversion)
// loses the flip at the next settle; such a site is reported, and the
// builder makes it public_flat_rw, which makes the named variable the
// storage.
int run_check(const char* stim, const char* sites_path) {
  Bench b(stim);
  const std::vector<Site> sites = load_sites(sites_path, b.ctx.get());
  for (int k = 0; k < 64; ++k) b.step();  // past reset and into the workload
  int lost = 0;
  for (const Site& s : sites) {
    const uint8_t before = s.data[0];
    flip(s, 0, 0);
    settle(b);
    const bool kept = s.data[0] != before;
    flip(s, 0, 0);
    settle(b);
    if (!kept) {
      printf("U %s\n", s.path.c_str());
      ++lost;
    }
  }
  printf("checked %zu sites, %d unreachable\n", sites.size(), lost);
  return 0;
}

int run_inject(const char* stim, const char* sites_path, const char* golden_path,
               const char* faults_path, uint64_t max_cycles, bool converge,
               const std::vector<uint32_t>& counter_regs) {
  Bench b(stim);
  const std::vector<Site> sites = load_sites(sites_path, b.ctx.get());
  const Golden g = read_golden(golden_path);
  const std::vector<Fault> faults = load_faults(faults_path, sites);
  // A RAM word reaches the design only through its read port, so an upset
  // in it changes nothing until the word is next read: if the golden run
  // writes it first the upset is masked, if it never touches it again the
  // upset is latent, both exactly, without running anything.  Only a word
  // read next is simulated.
  WordAccess word_access(sites.size());
  for (const Access& a : g.accesses) {
    auto& per_word = word_access[a.site];
    if (per_word.empty()) per_word.resize(sites[a.site].depth);
    per_word[a.word].push_back(a.key);
  }
  size_t next = 0;
  bool done = false;
  while (next < faults.size()) {
    // Faults at or beyond the end of the workload strike the idle core.
    while (next < faults.size() && (faults[next].cycle == b.cycle || done)) {
      const Fault& ft = faults[next++];
      if (converge && !word_access[ft.site].empty()) {
        const char next = next_access(word_access, ft.site, ft.word, ft.cycle);
        if (next == 'N') {
          report(ft, "done", g.cycles, true, true, false, true, g.regs);
          continue;
        }
        if (next == 'W') {
          report(ft, "done", ft.cycle, true, true, true, true, g.regs);
          continue;
        }
      }
      int fds[2];
      if (pipe(fds) != 0) die("pipe");
      fflush(stdout);
      const pid_t pid = fork();
      if (pid < 0) die("fork");
      if (pid == 0) {
        close(fds[0]);
        child(b, sites, g, word_access, ft, max_cycles, converge, fds[1]);
      }
      close(fds[1]);
      std::string msg;
      char buf[4096];
      ssize_t n;
      while ((n = read(fds[0], buf, sizeof buf)) > 0) msg.append(buf, static_cast<size_t>(n));
      close(fds[0]);
      int status = 0;
      waitpid(pid, &status, 0);
      char st[32];
      if (WIFSIGNALED(status)) {
        snprintf(st, sizeof st, "crash:%d", WTERMSIG(status));
        report(ft, st, 0, false, false, false, false, {});
      } else if (WEXITSTATUS(status) != 0 || msg.empty()) {
        snprintf(st, sizeof st, "exit:%d", WEXITSTATUS(status));
        report(ft, st, 0, false, false, false, false, {});
      } else if (msg[0] == 'C') {
        report(ft, "done", strtoull(msg.c_str() + 2, nullptr, 10), true, true, true, true, g.regs);
      } else if (msg[0] == 'L') {
        report(ft, "done", strtoull(msg.c_str() + 2, nullptr, 10), true, true, false, true, g.regs);
      } else if (msg[0] == 'S') {
        report(ft, "done", strtoull(msg.c_str() + 2, nullptr, 10), false, true, false, true,
               g.regs);
      } else if (msg[0] == 'K') {
        // The golden run's final registers with the correction counters as
        // far as they got: they count no more events than the golden run's.
        char* p = const_cast<char*>(msg.c_str()) + 2;
        const uint64_t cyc = strtoull(p, &p, 10);
        std::vector<uint32_t> now;
        while (*p) now.push_back(static_cast<uint32_t>(strtoul(p, &p, 10)));
        std::vector<uint32_t> regs = g.regs;
        for (uint32_t i : counter_regs)
          if (i < regs.size() && i < now.size()) regs[i] = g.regs[i] + now[i];
        report(ft, "done", cyc, true, false, false, true, regs);
      } else if (msg[0] == 'H') {
        report(ft, "hang", strtoull(msg.c_str() + 2, nullptr, 10), false, false, false, false, {});
      } else {
        char* p = const_cast<char*>(msg.c_str()) + 2;
        const uint64_t cyc = strtoull(p, &p, 10);
        const bool out_eq = strtol(p, &p, 10) != 0;
        const bool state_eq = strtol(p, &p, 10) != 0;
        std::vector<uint32_t> regs;
        while (*p) regs.push_back(static_cast<uint32_t>(strtoul(p, &p, 10)));
        report(ft, "done", cyc, out_eq, regs == g.regs, state_eq, false, regs);
      }
    }
    if (next >= faults.size()) break;
    if (!done)
      done = b.step();
    else
      ++b.cycle;  // past the end: the idle core's state does not change
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Verilated::commandArgs(1, argv);
  if (argc >= 6 && strcmp(argv[1], "golden") == 0)
    return run_golden(argv[2], argv[3], argv[4], strtoull(argv[5], nullptr, 10));
  if (argc >= 4 && strcmp(argv[1], "check") == 0) return run_check(argv[2], argv[3]);
  if (argc >= 8 && strcmp(argv[1], "inject") == 0) {
    // argv[8]: register-dump indices of the correction counters, "i,j" or "-".
    std::vector<uint32_t> counter_regs;
    if (argc >= 9)
      for (char* t = strtok(argv[8], ","); t; t = strtok(nullptr, ","))
        if (*t != '-') counter_regs.push_back(static_cast<uint32_t>(strtoul(t, nullptr, 10)));
    return run_inject(argv[2], argv[3], argv[4], argv[5], strtoull(argv[6], nullptr, 10),
                      strcmp(argv[7], "1") == 0, counter_regs);
  }
  fprintf(stderr,
          "usage: %s check STIM SITES | golden STIM SITES GOLDEN K | inject STIM SITES GOLDEN "
          "FAULTS MAX_CYCLES CONVERGE COUNTERS\n",
          argv[0]);
  return 2;
}
