// Fault-injection harness of dog_pyramid (the Gaussian and DoG pyramid): many
// injections per process, no recompilation per fault, outcomes judged layer by
// layer against the golden run (fault_injection/README.md, "The pyramid").
//
// The scheme is fi_frontend_tb.cpp's: one Verilator build with exactly the
// fault sites public (read-only to the optimiser), the sites reached through
// Verilator's symbol table, one process that replays the workload once and
// forks a child per fault at the fault's cycle.  The replay is dog_tb.cpp's
// (dut/dog/dv/harness): the same stimulus file (grey frames at one pixel per
// clock or with seeded idle cycles, idle gaps, resets), the same four reset
// cycles before it and the same assembly of the 24 layer streams into frames
// (a frame starts at its (0, 0) and takes the values in raster order; a value
// at any other position is an order error, dropped).  Two differences: a
// RESET op's cycles are counted (a fault's cycle counts every rising edge),
// and the run completes once every op is done and no stream has moved for
// 8*W + 256 cycles (dog_tb.cpp waits 64*W + 4096, a margin for full-size
// frames; here every child that runs to the end pays it).
//
// check STIM SITES
//   Reports the sites a flip cannot reach ("U path").
// golden STIM SITES GOLDEN K [FRAMES]
//   Runs the workload fault-free and writes GOLDEN: cycles, every RAM access,
//   a checkpoint every K cycles (state hashes, beats of every stream so far,
//   the RAM words), the beat streams, err_sof_o's pulses and the input frames;
//   FRAMES (optional) gets the layer frames in dog_tb.cpp's result format.
// inject STIM SITES GOLDEN FAULTS MAX_CYCLES CONVERGE WORK
//   FAULTS: "id site word bit[,bit...] cycle" a line, sorted by cycle.  One
//   line per fault on stdout:
//     R id status cycles out_eq state_eq early marks err_missing dfile recs
//   status: done | hang | crash:SIGNAL | exit:CODE (the other fields only for
//   done).  marks: bit j set when err_sof_o pulsed where the golden run's did
//   not, marking input frame j as abandoned (the frame open before the latest
//   s_sof_i); err_missing: golden pulses the run lacks.  recs: "-" or, comma
//   separated, every (frame slot, stream) that differs as
//   "j.s.lost.extra.cut.order.gd.dd" (s = 6k + i for G[k][i]; gd, dd the
//   differing G[k][i] and D[k][i-1] values, a missing value counting as
//   differing).  dfile 1: WORK/dd-ID.bin holds the DoG values of every
//   complete frame whose D differs ("j k i 0" bytes, u32 n, n x i16), for the
//   keypoint-level judgement of fault_injection/dog_classify.py.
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

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "Vdog_pyramid.h"
#include "Vdog_pyramid___024root.h"
#include "verilated.h"
#include "verilated_syms.h"

// Verilator's settle region of the model (not in the public header).
void Vdog_pyramid___024root___eval_settle(Vdog_pyramid___024root* vlSelf);

namespace {

constexpr int kOct = 4;
constexpr int kGauss = 6;
constexpr int kStreams = kOct * kGauss;  // stream s = 6k + i carries G[k][i] (and D[k][i-1])

[[noreturn]] void die(const char* what) {
  fprintf(stderr, "fi_dog_tb: %s\n", what);
  exit(2);
}

bool read_exact(FILE* f, void* p, size_t n) { return fread(p, 1, n, f) == n; }

uint32_t clog2(uint32_t n) {
  uint32_t b = 0;
  while ((1U << b) < n) ++b;
  return b;
}

// ---- Stimulus (dog_tb.cpp's format) -----------------------------------------

struct Op {
  uint8_t code = 0, idle = 0;
  uint32_t arg = 0;
  std::vector<uint8_t> bytes;
};

std::vector<Op> load_stimulus(const char* path, uint32_t* seed) {
  FILE* f = fopen(path, "rb");
  if (!f) die("cannot open the stimulus file");
  char magic[8];
  if (!read_exact(f, magic, 8) || memcmp(magic, "SQDOG001", 8) != 0 || !read_exact(f, seed, 4))
    die("not a pyramid stimulus file");
  std::vector<Op> ops;
  for (;;) {
    Op op;
    if (!read_exact(f, &op.code, 1) || op.code == 0) break;
    bool ok = true;
    if (op.code == 1) {
      ok = read_exact(f, &op.idle, 1) && read_exact(f, &op.arg, 4) && op.arg > 0;
      op.bytes.resize(op.arg);
      ok = ok && read_exact(f, op.bytes.data(), op.arg);
    } else if (op.code == 2 || op.code == 3) {
      ok = read_exact(f, &op.arg, 4) && op.arg > 0;
    } else {
      ok = false;
    }
    if (!ok) die("malformed stimulus op");
    ops.push_back(std::move(op));
  }
  fclose(f);
  if (*seed == 0) *seed = 1;  // xorshift's fixed point, as dog_tb.cpp
  return ops;
}

uint32_t next_rand(uint32_t* s) {
  uint32_t x = *s;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  return *s = x;
}

// ---- Sites ---------------------------------------------------------------------

// A dog_ring: its slots' RAM sites share the read port; one slot is written.
struct Ring {
  const VerilatedVar *we = nullptr, *wslot = nullptr, *waddr = nullptr, *re = nullptr,
                     *raddr = nullptr;
  std::vector<int> slot_site;  // slot -> site index (-1: none)
  uint32_t rep = 0;            // the site index its reads are traced under
};

struct Site {
  std::string path;
  uint32_t width = 0, depth = 0;
  uint8_t* data = nullptr;
  std::vector<uint8_t*> alias;
  uint32_t ent = 0;  // bytes per element; 0: a packed array, elements are bit ranges
  size_t bytes = 0;
  int ring = -1;  // a ring slot RAM: index into the rings
};

uint32_t read_small(const VerilatedVar* v) {
  uint32_t x = 0;
  memcpy(&x, v->datap(), v->entSize() < 4 ? v->entSize() : 4);
  return v->entBits() >= 32 ? x : x & ((1u << v->entBits()) - 1u);
}

const VerilatedVar* top_port(VerilatedContext* ctx, const std::string& name) {
  const VerilatedScope* sc = ctx->scopeFind("TOP.TOP");
  return sc ? sc->varFind(name.c_str()) : nullptr;
}

const VerilatedVar* find_var(VerilatedContext* ctx, const std::string& path) {
  const size_t dot = path.rfind('.');
  const std::string var = dot == std::string::npos ? path : path.substr(dot + 1);
  const std::string scope = dot == std::string::npos ? std::string("TOP.dog_pyramid")
                                                     : "TOP.dog_pyramid." + path.substr(0, dot);
  const VerilatedScope* sc = ctx->scopeFind(scope.c_str());
  const VerilatedVar* vp = sc ? sc->varFind(var.c_str()) : nullptr;
  if (!vp && dot == std::string::npos) vp = top_port(ctx, var);
  return vp;
}

// Sites file: "path width depth flags [alias ...]" a line (fi_frontend_tb.cpp's).
std::vector<Site> load_sites(const char* path, VerilatedContext* ctx, std::vector<Ring>* rings) {
  FILE* f = fopen(path, "r");
  if (!f) die("cannot open the site file");
  std::vector<Site> sites;
  std::map<std::string, int> ring_of;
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
    s.width = static_cast<uint32_t>(strtoul(w, nullptr, 10));
    s.depth = static_cast<uint32_t>(strtoul(d, nullptr, 10));
    const VerilatedVar* vp = find_var(ctx, s.path);
    if (!vp) {
      fprintf(stderr, "fi_dog_tb: site %s is not visible in the model\n", s.path.c_str());
      exit(2);
    }
    const bool unpacked = vp->udims() > 0;
    const uint32_t depth = unpacked ? static_cast<uint32_t>(vp->elements(1)) : 1u;
    const bool packed = !unpacked && s.depth > 1 && vp->entBits() == s.width * s.depth;
    if (!packed && (vp->entBits() != s.width || depth != s.depth)) {
      fprintf(stderr, "fi_dog_tb: site %s is %u x %u in the model, %u x %u in the site table\n",
              s.path.c_str(), vp->entBits(), depth, s.width, s.depth);
      exit(2);
    }
    s.data = static_cast<uint8_t*>(vp->datap());
    s.ent = packed ? 0 : vp->entSize();
    s.bytes = vp->totalSize();
    const size_t at = s.path.rfind(".g_slot[");
    if (unpacked && depth > 1) {
      // A ring slot (dog_ring's g_slot[s].mem): the ring's ports are one scope up.
      if (at == std::string::npos) die("a RAM site outside a dog_ring");
      const std::string scope = s.path.substr(0, at);
      const uint32_t slot = static_cast<uint32_t>(strtoul(s.path.c_str() + at + 8, nullptr, 10));
      auto it = ring_of.find(scope);
      if (it == ring_of.end()) {
        Ring r;
        r.we = find_var(ctx, scope + ".we_i");
        r.wslot = find_var(ctx, scope + ".wslot_i");
        r.waddr = find_var(ctx, scope + ".waddr_i");
        r.re = find_var(ctx, scope + ".re_i");
        r.raddr = find_var(ctx, scope + ".raddr_i");
        if (!(r.we && r.wslot && r.waddr && r.re && r.raddr)) {
          fprintf(stderr, "fi_dog_tb: the ports of %s are not visible\n", scope.c_str());
          exit(2);
        }
        r.rep = static_cast<uint32_t>(sites.size());
        rings->push_back(r);
        it = ring_of.emplace(scope, static_cast<int>(rings->size()) - 1).first;
      }
      Ring& r = (*rings)[it->second];
      if (r.slot_site.size() <= slot) r.slot_site.resize(slot + 1, -1);
      r.slot_site[slot] = static_cast<int>(sites.size());
      s.ring = it->second;
    }
    std::vector<std::string> names;
    if (s.path.find('.') == std::string::npos) names.push_back("TOP." + s.path);
    while (const char* a = strtok(nullptr, " \n")) {
      names.push_back(a);
      if (!strchr(a, '.')) names.push_back(std::string("TOP.") + a);
    }
    for (const std::string& a : names) {
      const VerilatedVar* ap =
          a.rfind("TOP.", 0) == 0 ? top_port(ctx, a.substr(4)) : find_var(ctx, a);
      uint8_t* p = ap ? static_cast<uint8_t*>(ap->datap()) : nullptr;
      if (p && p != s.data && ap->totalSize() == s.bytes && ap->entBits() == vp->entBits() &&
          std::find(s.alias.begin(), s.alias.end(), p) == s.alias.end())
        s.alias.push_back(p);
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

void flip(const Site& s, uint32_t word, uint32_t bit) {
  const size_t abs = s.ent ? size_t(word) * s.ent * 8 + bit : size_t(word) * s.width + bit;
  const size_t at = abs / 8;
  const uint8_t mask = static_cast<uint8_t>(1u << (abs % 8));
  s.data[at] ^= mask;
  for (uint8_t* a : s.alias) a[at] ^= mask;
}

// ---- The bench: DUT, stimulus replay, the 24 beat streams -------------------------

// A beat: G (12 bits), D (13), row (11), column (11).
constexpr int kDShift = 12, kRowShift = 25, kColShift = 36;

uint32_t bits(const uint32_t* words, uint32_t lsb, uint32_t width) {
  uint64_t v = words[lsb / 32];
  if ((lsb % 32) + width > 32) v |= static_cast<uint64_t>(words[lsb / 32 + 1]) << 32;
  return static_cast<uint32_t>((v >> (lsb % 32)) & ((1ULL << width) - 1));
}

struct Checkpoint {
  uint64_t cycle, hash, hash_nr, nerr;  // hash_nr: without the traced RAMs
  uint64_t nb[kStreams];                // beats of every stream so far
};

struct Access {
  uint64_t key;         // posedge << 1 | is_write
  uint32_t site, word;  // a read: the ring's rep site; a write: the slot's site
};

struct Golden {
  uint64_t cycles = 0, final_hash = 0, interval = 0, snap_bytes = 0;
  std::vector<Access> accesses;
  std::vector<Checkpoint> checkpoints;
  std::vector<uint64_t> errs, sofs, lasts;
  std::vector<uint64_t> beats[kStreams];
  std::vector<uint32_t> when[kStreams];
  std::vector<uint8_t> snaps;
};

struct Bench {
  std::unique_ptr<VerilatedContext> ctx;
  std::unique_ptr<Vdog_pyramid> top;
  std::vector<Op> ops;
  uint32_t seed = 1, roww = 0, colw = 0;
  uint64_t cycle = 0, quiet = 0, quiet_limit = 0;
  size_t pc = 0, pos = 0;
  uint32_t wait = 0;
  std::vector<uint64_t> beats[kStreams];
  std::vector<uint32_t> when[kStreams];
  std::vector<uint64_t> errs, sofs, lasts;
  const Golden* golden = nullptr;  // a faulty run: compare beats as they come
  bool out_diff = false;
  std::vector<Access>* trace = nullptr;  // the golden run: record RAM accesses
  const std::vector<Ring>* rings = nullptr;

  explicit Bench(const char* stim) : ctx(new VerilatedContext), top(new Vdog_pyramid(ctx.get())) {
    ops = load_stimulus(stim, &seed);
    roww = clog2(SQ_H);
    colw = clog2(SQ_W);
    quiet_limit = 8ULL * SQ_W + 256;
    top->s_valid_i = 0;
    top->s_sof_i = 0;
    top->s_data_i = 0;
    top->rst_ni = 0;
    for (int i = 0; i < 4; ++i) {
      top->clk_i = 0;
      top->eval();
      top->clk_i = 1;
      top->eval();
    }
    top->rst_ni = 1;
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
      const uint64_t g = bits(top->m_gauss_o.data(), s * 12, 12);
      const uint64_t d = i ? bits(top->m_dog_o.data(), (k * (kGauss - 1) + i - 1) * 13, 13) : 0;
      const uint64_t row = bits(top->m_row_o.data(), s * roww, roww);
      const uint64_t col = bits(top->m_col_o.data(), s * colw, colw);
      emit(s, g | d << kDShift | row << kRowShift | col << kColShift);
    }
    return true;
  }

  // RAM ports as the coming edge samples them; a read and a write of one word
  // at one edge read the old word (read-first), so the read sorts first.
  void record_accesses() {
    const uint64_t edge = (cycle + 1) << 1;
    for (const Ring& r : *rings) {
      if (read_small(r.re)) trace->push_back({edge, r.rep, read_small(r.raddr)});
      if (read_small(r.we)) {
        const uint32_t slot = read_small(r.wslot);
        if (slot < r.slot_site.size() && r.slot_site[slot] >= 0)
          trace->push_back(
              {edge | 1, static_cast<uint32_t>(r.slot_site[slot]), read_small(r.waddr)});
      }
    }
  }

  // One clock cycle; true when the workload is complete.
  bool step() {
    const Op* op = pc < ops.size() ? &ops[pc] : nullptr;
    top->clk_i = 0;
    top->s_valid_i = 0;
    top->s_sof_i = 0;
    top->rst_ni = 1;
    bool send = false;
    if (op && op->code == 1) {
      // The first pixel of a frame comes without a draw (dog_tb.cpp).
      send = pos == 0 || next_rand(&seed) % 100 >= op->idle;
      if (send) {
        top->s_valid_i = 1;
        top->s_sof_i = pos == 0;
        top->s_data_i = op->bytes[pos];
      }
    } else if (op && op->code == 3) {
      top->rst_ni = 0;
    }
    top->eval();
    if (trace) record_accesses();
    const bool moved = sample();
    if (top->err_sof_o) {
      errs.push_back(cycle);
      if (golden && !out_diff) {
        const size_t n = errs.size() - 1;
        if (n >= golden->errs.size() || golden->errs[n] != cycle) out_diff = true;
      }
    }
    top->clk_i = 1;
    top->eval();
    if (send) {
      if (pos == 0) {
        sofs.push_back(cycle);
        lasts.push_back(cycle);
      }
      lasts.back() = cycle;
      if (++pos == op->bytes.size()) {
        pos = 0;
        ++pc;
      }
    } else if (op && (op->code == 2 || op->code == 3)) {
      if (wait == 0) wait = op->arg;
      if (wait <= 1) {
        wait = 0;
        ++pc;
      } else {
        --wait;
      }
    }
    quiet = moved ? 0 : quiet + 1;
    ++cycle;
    return pc >= ops.size() && quiet >= quiet_limit;
  }

  // skip_rams: leave out the ring slots (compared word by word instead).
  uint64_t state_hash(const std::vector<Site>& sites, bool skip_rams = false) const {
    uint64_t h = 0x5173'6674'646f'6731ULL;
    for (const Site& s : sites)
      if (!(skip_rams && s.ring >= 0)) h = hash_bytes(h, s.data, s.bytes);
    // The bench's own state decides the DUT's future inputs and completion.
    h = mix(h, pc);
    h = mix(h, pos);
    h = mix(h, wait);
    h = mix(h, seed);
    h = mix(h, quiet < quiet_limit ? quiet : quiet_limit);
    return h;
  }
};

// ---- Layer frames ----------------------------------------------------------------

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

std::vector<Frame> golden_frames[kStreams];

void assemble_golden(const Golden& g) {
  for (int s = 0; s < kStreams; ++s) {
    const int k = s / kGauss;
    golden_frames[s] = assemble(g.beats[s], g.when[s], SQ_W >> k, SQ_H >> k).frames;
  }
}

// ---- Golden file ---------------------------------------------------------------------

constexpr int kHeader = 12;

void write_golden(const char* path, const Golden& g) {
  FILE* f = fopen(path, "wb");
  if (!f) die("cannot write the golden file");
  uint64_t total = 0;
  for (int s = 0; s < kStreams; ++s) total += g.beats[s].size();
  const uint64_t hdr[kHeader] = {g.cycles,      g.final_hash,      g.interval,
                                 g.snap_bytes,  g.accesses.size(), g.checkpoints.size(),
                                 g.errs.size(), g.sofs.size(),     kStreams,
                                 total,         g.snaps.size(),    0};
  fwrite("SQFIDG01", 1, 8, f);
  fwrite(hdr, 8, kHeader, f);
  fwrite(g.accesses.data(), sizeof(Access), g.accesses.size(), f);
  fwrite(g.checkpoints.data(), sizeof(Checkpoint), g.checkpoints.size(), f);
  fwrite(g.errs.data(), 8, g.errs.size(), f);
  fwrite(g.sofs.data(), 8, g.sofs.size(), f);
  fwrite(g.lasts.data(), 8, g.lasts.size(), f);
  for (int s = 0; s < kStreams; ++s) {
    const uint64_t n = g.beats[s].size();
    fwrite(&n, 8, 1, f);
    fwrite(g.beats[s].data(), 8, n, f);
    fwrite(g.when[s].data(), 4, n, f);
  }
  fwrite(g.snaps.data(), 1, g.snaps.size(), f);
  fclose(f);
}

Golden read_golden(const char* path) {
  FILE* f = fopen(path, "rb");
  if (!f) die("cannot open the golden file");
  char magic[8];
  uint64_t hdr[kHeader];
  if (!read_exact(f, magic, 8) || memcmp(magic, "SQFIDG01", 8) != 0 ||
      !read_exact(f, hdr, 8 * kHeader) || hdr[8] != kStreams)
    die("not a pyramid golden file");
  Golden g;
  g.cycles = hdr[0];
  g.final_hash = hdr[1];
  g.interval = hdr[2];
  g.snap_bytes = hdr[3];
  g.accesses.resize(hdr[4]);
  g.checkpoints.resize(hdr[5]);
  g.errs.resize(hdr[6]);
  g.sofs.resize(hdr[7]);
  g.lasts.resize(hdr[7]);
  g.snaps.resize(hdr[10]);
  bool ok = read_exact(f, g.accesses.data(), sizeof(Access) * g.accesses.size()) &&
            read_exact(f, g.checkpoints.data(), sizeof(Checkpoint) * g.checkpoints.size()) &&
            read_exact(f, g.errs.data(), 8 * g.errs.size()) &&
            read_exact(f, g.sofs.data(), 8 * g.sofs.size()) &&
            read_exact(f, g.lasts.data(), 8 * g.lasts.size());
  for (int s = 0; ok && s < kStreams; ++s) {
    uint64_t n = 0;
    ok = read_exact(f, &n, 8);
    g.beats[s].resize(n);
    g.when[s].resize(n);
    ok = ok && read_exact(f, g.beats[s].data(), 8 * n) && read_exact(f, g.when[s].data(), 4 * n);
  }
  if (!ok || !read_exact(f, g.snaps.data(), g.snaps.size())) die("truncated pyramid golden file");
  fclose(f);
  return g;
}

void put8(FILE* o, uint8_t v) { fwrite(&v, 1, 1, o); }
void put32(FILE* o, uint32_t v) { fwrite(&v, 4, 1, o); }
void put64(FILE* o, uint64_t v) { fwrite(&v, 8, 1, o); }

// The layer frames in dog_tb.cpp's result format ("SQDRS001").
void write_frames(const char* path, const Golden& g) {
  FILE* o = fopen(path, "wb");
  if (!o) die("cannot write the frames file");
  fwrite("SQDRS001", 1, 8, o);
  put32(o, SQ_W);
  put32(o, SQ_H);
  for (int s = 0; s < kStreams; ++s) {
    for (const Frame& fr : golden_frames[s]) {
      fputc('F', o);
      put8(o, static_cast<uint8_t>(s / kGauss));
      put8(o, static_cast<uint8_t>(s % kGauss));
      put32(o, static_cast<uint32_t>(fr.v.size()));
      put32(o, fr.first);
      put32(o, fr.last);
      for (uint64_t b : fr.v) {
        const uint16_t gv = b & 0xFFF;
        fwrite(&gv, 2, 1, o);
      }
      if (s % kGauss)
        for (uint64_t b : fr.v) {
          const uint32_t d = (b >> kDShift) & 0x1FFF;
          const int16_t dv = static_cast<int16_t>(d & 0x1000 ? int32_t(d) - 0x2000 : int32_t(d));
          fwrite(&dv, 2, 1, o);
        }
    }
  }
  fputc('I', o);
  put32(o, static_cast<uint32_t>(g.sofs.size()));
  for (size_t n = 0; n < g.sofs.size(); ++n) {
    put32(o, static_cast<uint32_t>(g.sofs[n]));
    put32(o, static_cast<uint32_t>(g.lasts[n]));
  }
  fputc('E', o);
  put32(o, static_cast<uint32_t>(g.errs.size()));
  for (uint64_t e : g.errs) put32(o, static_cast<uint32_t>(e));
  fputc('T', o);
  put64(o, g.cycles);
  fputc('X', o);
  put64(o, 0);
  fclose(o);
}

void snapshot(const std::vector<Site>& sites, std::vector<uint8_t>& out) {
  for (const Site& s : sites)
    if (s.ring >= 0) out.insert(out.end(), s.data, s.data + size_t(s.depth) * s.ent);
}

int run_golden(const char* stim, const char* sites_path, const char* out, uint64_t interval,
               const char* frames_path) {
  Bench b(stim);
  std::vector<Ring> rings;
  const std::vector<Site> sites = load_sites(sites_path, b.ctx.get(), &rings);
  Golden g;
  g.interval = interval;
  b.trace = &g.accesses;
  b.rings = &rings;
  const uint64_t limit = 4000000000ULL;
  for (;;) {
    const bool done = b.step();
    if (b.cycle % interval == 0) {
      Checkpoint cp{b.cycle, b.state_hash(sites), b.state_hash(sites, true), b.errs.size(), {}};
      for (int s = 0; s < kStreams; ++s) cp.nb[s] = b.beats[s].size();
      g.checkpoints.push_back(cp);
      const size_t before = g.snaps.size();
      snapshot(sites, g.snaps);
      g.snap_bytes = g.snaps.size() - before;
    }
    if (done) break;
    if (b.cycle >= limit) die("the golden run does not complete");
  }
  b.trace = nullptr;
  g.cycles = b.cycle;
  g.final_hash = b.state_hash(sites);
  g.errs = b.errs;
  g.sofs = b.sofs;
  g.lasts = b.lasts;
  for (int s = 0; s < kStreams; ++s) {
    g.beats[s] = std::move(b.beats[s]);
    g.when[s] = std::move(b.when[s]);
  }
  write_golden(out, g);
  assemble_golden(g);
  if (frames_path) write_frames(frames_path, g);
  printf("golden cycles=%llu accesses=%zu sites=%zu\n", static_cast<unsigned long long>(g.cycles),
         g.accesses.size(), sites.size());
  return 0;
}

// ---- Injection -------------------------------------------------------------------------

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
  char bitlist[4096];
  while (fscanf(f, "%llu %u %u %4095s %llu", &id, &site, &word, bitlist, &cyc) == 5) {
    Fault ft{id, site, word, {}, cyc};
    if (site >= sites.size() || word >= sites[site].depth) die("fault outside its site");
    for (char* t = strtok(bitlist, ","); t; t = strtok(nullptr, ",")) {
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

void report(const Fault& ft, const std::string& status, uint64_t cycles, const std::string& rest) {
  printf("R %llu %s %llu%s\n", static_cast<unsigned long long>(ft.id), status.c_str(),
         static_cast<unsigned long long>(cycles), rest.c_str());
  fflush(stdout);
}

void settle(Bench& b) { Vdog_pyramid___024root___eval_settle(b.top->rootp); }

// The golden run's RAM accesses by word: reads per ring (under its rep site),
// writes per slot site.
struct WordAccess {
  std::vector<std::vector<std::vector<uint64_t>>> reads, writes;  // site -> word -> edges
};

// The golden run's next access of a RAM word after `cycle` edges: 'R', 'W', 'N'.
char next_access(const WordAccess& wa, const std::vector<Site>& sites,
                 const std::vector<Ring>& rings, uint32_t site, uint32_t word, uint64_t cycle) {
  const uint64_t from = cycle + 1;
  auto next = [&](const std::vector<std::vector<uint64_t>>& per_word) {
    if (per_word.empty()) return UINT64_MAX;
    const std::vector<uint64_t>& e = per_word[word];
    const auto it = std::lower_bound(e.begin(), e.end(), from);
    return it == e.end() ? UINT64_MAX : *it;
  };
  const uint64_t r = next(wa.reads[rings[sites[site].ring].rep]);
  const uint64_t w = next(wa.writes[site]);
  if (r == UINT64_MAX && w == UINT64_MAX) return 'N';
  return r <= w ? 'R' : 'W';  // read-first at one edge
}

// At checkpoint k: is the state the golden run's?  0 (no), 'C' (equal, or
// differing only in RAM words the golden run writes before it reads them) or
// 'L' (also in words never accessed again).  REQ-FI-5.
char decide(const Bench& b, const std::vector<Site>& sites, const std::vector<Ring>& rings,
            const Golden& g, const WordAccess& wa, size_t k) {
  const Checkpoint& cp = g.checkpoints[k];
  if (cp.hash == b.state_hash(sites)) return 'C';
  if (cp.hash_nr != b.state_hash(sites, true)) return 0;
  const uint8_t* snap = g.snaps.data() + k * g.snap_bytes;
  bool frozen = false;
  size_t off = 0;
  for (uint32_t si = 0; si < sites.size(); ++si) {
    const Site& s = sites[si];
    if (s.ring < 0) continue;
    for (uint32_t w = 0; w < s.depth; ++w, off += s.ent) {
      if (memcmp(s.data + size_t(w) * s.ent, snap + off, s.ent) == 0) continue;
      const char next = next_access(wa, sites, rings, si, w, b.cycle);
      if (next == 'R') return 0;
      frozen |= next == 'N';
    }
  }
  return frozen ? 'L' : 'C';
}

// The judgement of a finished run: marks, pulses missing, every differing
// (frame, stream), and the DoG values of the complete frames whose D differs.
std::string judge(const Bench& b, const Golden& g, const Fault& ft, const char* work, bool state_eq,
                  bool early) {
  uint64_t marks = 0, missing = 0;
  for (uint64_t p : b.errs)
    if (!std::binary_search(g.errs.begin(), g.errs.end(), p)) {
      const int64_t before = std::lower_bound(g.sofs.begin(), g.sofs.end(), p) - g.sofs.begin();
      const int64_t j = std::max<int64_t>(0, before - 2);
      marks |= 1ULL << std::min<int64_t>(j, 63);
    }
  for (uint64_t p : g.errs)
    if (!std::binary_search(b.errs.begin(), b.errs.end(), p)) ++missing;
  std::string recs;
  FILE* df = nullptr;
  const std::string dpath = std::string(work) + "/dd-" + std::to_string(ft.id) + ".bin";
  for (int s = 0; s < kStreams; ++s) {
    const int k = s / kGauss, i = s % kGauss;
    const uint32_t w = SQ_W >> k, h = SQ_H >> k;
    const Assembled a = assemble(b.beats[s], b.when[s], w, h);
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
      if (!df && !(df = fopen(dpath.c_str(), "wb"))) die("cannot write the DoG difference file");
      const Frame& fr = a.frames[r.paired];
      const uint8_t head[4] = {static_cast<uint8_t>(j), static_cast<uint8_t>(k),
                               static_cast<uint8_t>(i), 0};
      fwrite(head, 1, 4, df);
      put32(df, static_cast<uint32_t>(fr.v.size()));
      for (uint64_t v : fr.v) {
        const uint32_t d = (v >> kDShift) & 0x1FFF;
        const int16_t dv = static_cast<int16_t>(d & 0x1000 ? int32_t(d) - 0x2000 : int32_t(d));
        fwrite(&dv, 2, 1, df);
      }
    }
  }
  if (df) fclose(df);
  const bool out_eq = recs.empty() && !marks && !missing;
  char head[160];
  snprintf(head, sizeof head, "D %llu %d %d %d %llu %llu %d ",
           static_cast<unsigned long long>(b.cycle), out_eq, state_eq, early,
           static_cast<unsigned long long>(marks), static_cast<unsigned long long>(missing),
           df != nullptr);
  return head + (recs.empty() ? std::string("-") : recs);
}

// From checkpoint k on, the run is the golden run's: its remaining beats and pulses.
void take_golden_future(Bench& b, const Golden& g, size_t k) {
  const Checkpoint& cp = g.checkpoints[k];
  for (int s = 0; s < kStreams; ++s) {
    b.beats[s].insert(b.beats[s].end(), g.beats[s].begin() + cp.nb[s], g.beats[s].end());
    b.when[s].insert(b.when[s].end(), g.when[s].begin() + cp.nb[s], g.when[s].end());
  }
  b.errs.insert(b.errs.end(), g.errs.begin() + cp.nerr, g.errs.end());
  b.cycle = g.cycles;
}

[[noreturn]] void child(Bench& b, const std::vector<Site>& sites, const std::vector<Ring>& rings,
                        const Golden& g, const WordAccess& wa, const Fault& ft, uint64_t max_cycles,
                        bool converge, const char* work, int fd) {
  const int devnull = getenv("SIFTQUAL_FI_STDERR") ? -1 : open("/dev/null", O_WRONLY);
  if (devnull >= 0) dup2(devnull, 2);
  for (uint32_t bit : ft.bits) flip(sites[ft.site], ft.word, bit);
  settle(b);
  b.golden = &g;
  auto send = [&](const std::string& msg) {
    if (write(fd, msg.c_str(), msg.size() + 1) < 0) _exit(4);
    _exit(0);
  };
  for (;;) {
    const bool done = b.step();
    if (converge && b.cycle % g.interval == 0) {
      const size_t k = b.cycle / g.interval - 1;
      const char d = k < g.checkpoints.size() ? decide(b, sites, rings, g, wa, k) : 0;
      if (d) {
        const Checkpoint& cp = g.checkpoints[k];
        bool same = !b.out_diff && cp.nerr == b.errs.size();
        for (int s = 0; same && s < kStreams; ++s) same = cp.nb[s] == b.beats[s].size();
        if (same) send(std::string(1, d) + " " + std::to_string(b.cycle));
        take_golden_future(b, g, k);
        send(judge(b, g, ft, work, d == 'C', true));
      }
    }
    if (done) break;
    if (b.cycle >= max_cycles) send("H " + std::to_string(b.cycle));
  }
  send(judge(b, g, ft, work, b.state_hash(sites) == g.final_hash, false));
}

int run_check(const char* stim, const char* sites_path) {
  Bench b(stim);
  std::vector<Ring> rings;
  const std::vector<Site> sites = load_sites(sites_path, b.ctx.get(), &rings);
  for (int k = 0; k < 64; ++k) b.step();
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
  printf("checked %zu sites (%zu rings), %d unreachable\n", sites.size(), rings.size(), lost);
  return 0;
}

int run_inject(const char* stim, const char* sites_path, const char* golden_path,
               const char* faults_path, uint64_t max_cycles, bool converge, const char* work) {
  Bench b(stim);
  std::vector<Ring> rings;
  const std::vector<Site> sites = load_sites(sites_path, b.ctx.get(), &rings);
  const Golden g = read_golden(golden_path);
  assemble_golden(g);
  const std::vector<Fault> faults = load_faults(faults_path, sites);
  WordAccess wa;
  wa.reads.resize(sites.size());
  wa.writes.resize(sites.size());
  for (const Access& a : g.accesses) {
    auto& per_word = (a.key & 1) ? wa.writes[a.site] : wa.reads[a.site];
    if (per_word.empty()) per_word.resize(sites[a.site].depth);
    per_word[a.word].push_back(a.key >> 1);
  }
  const std::string eq_masked = " 1 1 1 0 0 0 -", eq_latent = " 1 0 1 0 0 0 -";
  size_t next = 0;
  bool done = false;
  while (next < faults.size()) {
    while (next < faults.size() && (faults[next].cycle == b.cycle || done)) {
      const Fault& ft = faults[next++];
      // A RAM word reaches the design only through its read port (REQ-FI-5 (c)).
      if (converge && sites[ft.site].ring >= 0) {
        const char na = next_access(wa, sites, rings, ft.site, ft.word, ft.cycle);
        if (na == 'N') {
          report(ft, "done", g.cycles, eq_latent);
          continue;
        }
        if (na == 'W') {
          report(ft, "done", ft.cycle, eq_masked);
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
        child(b, sites, rings, g, wa, ft, max_cycles, converge, work, fds[1]);
      }
      close(fds[1]);
      std::string msg;
      char buf[4096];
      ssize_t n;
      while ((n = read(fds[0], buf, sizeof buf)) > 0) msg.append(buf, static_cast<size_t>(n));
      close(fds[0]);
      int status = 0;
      waitpid(pid, &status, 0);
      if (!msg.empty() && msg.back() == '\0') msg.pop_back();
      if (WIFSIGNALED(status)) {
        report(ft, "crash:" + std::to_string(WTERMSIG(status)), 0, "");
      } else if (WEXITSTATUS(status) != 0 || msg.empty()) {
        report(ft, "exit:" + std::to_string(WEXITSTATUS(status)), 0, "");
      } else if (msg[0] == 'C' || msg[0] == 'L') {
        const uint64_t cyc = strtoull(msg.c_str() + 2, nullptr, 10);
        report(ft, "done", cyc, msg[0] == 'C' ? eq_masked : eq_latent);
      } else if (msg[0] == 'H') {
        report(ft, "hang", strtoull(msg.c_str() + 2, nullptr, 10), "");
      } else {
        const size_t sp = msg.find(' ', 2);
        report(ft, "done", strtoull(msg.c_str() + 2, nullptr, 10), msg.substr(sp));
      }
    }
    if (next >= faults.size()) break;
    if (!done)
      done = b.step();
    else
      ++b.cycle;  // past the end: the quiet pyramid's state does not change
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Verilated::commandArgs(1, argv);
  if (argc >= 6 && strcmp(argv[1], "golden") == 0)
    return run_golden(argv[2], argv[3], argv[4], strtoull(argv[5], nullptr, 10),
                      argc >= 7 ? argv[6] : nullptr);
  if (argc >= 4 && strcmp(argv[1], "check") == 0) return run_check(argv[2], argv[3]);
  if (argc >= 9 && strcmp(argv[1], "inject") == 0)
    return run_inject(argv[2], argv[3], argv[4], argv[5], strtoull(argv[6], nullptr, 10),
                      strcmp(argv[7], "1") == 0, argv[8]);
  fprintf(stderr,
          "usage: %s check STIM SITES | golden STIM SITES GOLDEN K [FRAMES] | inject STIM SITES "
          "GOLDEN FAULTS MAX_CYCLES CONVERGE WORK\n",
          argv[0]);
  return 2;
}
