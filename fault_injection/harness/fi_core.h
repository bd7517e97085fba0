// The fault-injection core of the three harnesses: fi_tb.cpp (match_top),
// fi_frontend_tb.cpp (frontend_top) and fi_dog_tb.cpp (dog_pyramid).  Each of
// them is a block adapter on this core: its reset, one clock cycle, the
// capture of its outputs, its outcome fields and its golden payload; the
// rest is here.
//
// The scheme: one Verilator build per shape with exactly the fault sites
// public (a control file generated from the site table makes them
// public_flat_rd, read-only to Verilator's optimiser), the sites reached
// through Verilator's symbol table (VerilatedScope / VerilatedVar): the raw
// storage of each variable, so a flip is a read-modify-write of one bit and
// a state hash is a pass over the storage.  One process replays the workload
// once; at each fault's cycle it forks, the child flips the bits and runs
// on, and the parent waits for it and goes on to the next fault.
//
// check STIM SITES
//   Reports the sites a flip cannot reach ("U path") and a summary line.
// golden STIM SITES GOLDEN K [FRAMES]
//   Runs the workload fault-free and writes GOLDEN (the block's format): the
//   cycles, the final state hash, every RAM access, a checkpoint every K
//   cycles and the block's outputs; FRAMES (where the block has one) gets
//   its outputs in its plain harness's result format.
// inject STIM SITES GOLDEN FAULTS MAX_CYCLES CONVERGE [ARG]
//   FAULTS: "id site word bit[,bit...] cycle" a line, sorted by cycle.  A
//   child ends at completion, at MAX_CYCLES (hang) or, CONVERGE=1, at a
//   checkpoint where it has the golden run's future (REQ-FI-5).  One line per
//   fault on stdout, "R id status cycles ..." (the block's fields), status
//   done | hang | crash:SIGNAL | exit:CODE.  ARG is the block's (the
//   matching core's correction-counter registers, the pyramid's work folder).
//
// Sites file: "path width depth flags [alias ...]" a line; flags "-" or "c"
// (a correction counter, which the matching core's checkpoints hash apart).
// A site of depth > 1 is an unpacked array (elements of entSize bytes) or a
// packed one (Verilator keeps it as one value; element w is bits
// [w*width, (w+1)*width), index 0 lowest, as [N-1:0] declares it).
// Verilator keeps one name of a net as its storage and the others as copies
// that the settle region recomputes, so a flip goes to every name of the
// net: the storage takes it and the copies follow.  A port of the top has
// one more name, the model's own copy of it (scope "TOP.TOP"), which
// Verilator may keep as the storage.

#ifndef FI_CORE_H_
#define FI_CORE_H_

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "../../dut/dv/harness/sq_tb.h"
#include "verilated.h"
#include "verilated_syms.h"

namespace sq::fi {

// The harness's name, the prefix of its error messages (run() sets it).
inline const char* harness = "fi";

[[noreturn]] __attribute__((format(printf, 1, 2))) inline void die(const char* fmt, ...) {
  fprintf(stderr, "%s: ", harness);
  va_list ap;
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fputc('\n', stderr);
  exit(2);
}

// A stimulus loader's error as the fault-injection harnesses word it.
inline void die_on(StimulusError e, const char* kind) {
  switch (e) {
    case StimulusError::kNone: return;
    case StimulusError::kOpen: die("cannot open the stimulus file");
    case StimulusError::kNotStimulus: die("not a %s file", kind);
    case StimulusError::kMalformedOp: die("malformed stimulus op");
  }
}

// ---- State hash ---------------------------------------------------------------

inline uint64_t mix(uint64_t h, uint64_t v) {
  h ^= v + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
  return h * 0xFF51AFD7ED558CCDULL;
}

// mix() of every value in turn.
template <class... More>
uint64_t mix(uint64_t h, uint64_t v, uint64_t w, More... more) {
  return mix(mix(h, v), w, more...);
}

inline uint64_t hash_bytes(uint64_t h, const uint8_t* p, size_t n) {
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

// ---- Sites --------------------------------------------------------------------

struct Site {
  std::string path;
  uint32_t width = 0, depth = 0;
  uint8_t* data = nullptr;      // element 0 of the variable
  std::vector<uint8_t*> alias;  // the same net under other names
  uint32_t ent = 0;             // bytes per element; 0: a packed array, elements are bit ranges
  // An element that is itself an unpacked array (mem_q[2][NR][37] is 2 elements
  // of NR*37 values): bits per value and bytes per value, as Verilator stores
  // them one after another; 0 for an element of one value.
  uint32_t sub_bits = 0, sub_bytes = 0;
  size_t bytes = 0;      // bytes of the whole variable
  bool counter = false;  // flag "c": a correction counter
  int ram = -1;          // a RAM with traced ports: index into the RAMs
};

// A RAM's ports, for the golden access trace.  A plain RAM (match_bank_ram,
// gvsp_rx_ram, bayer_line_ram) is one site with its ports in its scope.  A
// dog_ring's slots (the pyramid's, the keypoint core's window rings and line
// RAMs) are one site each, written one at a time (wslot_i) and read through
// one shared port: its reads are traced under one of them.
struct Ram {
  const VerilatedVar *we = nullptr, *re = nullptr, *waddr = nullptr, *raddr = nullptr;
  const VerilatedVar* wslot = nullptr;  // a ring: the slot a write goes to
  std::vector<int> slot_site;           // slot -> site index (-1: none)
  uint32_t rep = 0;                     // the site index its reads are traced under
};

inline uint32_t read_small(const VerilatedVar* v) {
  uint32_t x = 0;
  memcpy(&x, v->datap(), v->entSize() < 4 ? v->entSize() : 4);
  return v->entBits() >= 32 ? x : x & ((1u << v->entBits()) - 1u);
}

// The model's own copy of a port of the top: its scope is "TOP" under the
// model's name "TOP" (VerilatedScope prefixes it).
inline const VerilatedVar* top_port(VerilatedContext* ctx, const std::string& name) {
  const VerilatedScope* sc = ctx->scopeFind("TOP.TOP");
  return sc ? sc->varFind(name.c_str()) : nullptr;
}

// A variable by its path below the top module `top`; a name with no dot
// that the top module does not hold is a port of the top.
inline const VerilatedVar* find_var(VerilatedContext* ctx, const std::string& top,
                                    const std::string& path) {
  const size_t dot = path.rfind('.');
  const std::string var = dot == std::string::npos ? path : path.substr(dot + 1);
  const std::string scope =
      "TOP." + top + (dot == std::string::npos ? "" : "." + path.substr(0, dot));
  const VerilatedScope* sc = ctx->scopeFind(scope.c_str());
  const VerilatedVar* vp = sc ? sc->varFind(var.c_str()) : nullptr;
  if (!vp && dot == std::string::npos) vp = top_port(ctx, var);
  return vp;
}

// The ports of the plain RAM at site `idx` (we_i, re_i, waddr_i, raddr_i in its
// scope); -1 when it has none.
inline int plain_ram(VerilatedContext* ctx, const std::string& top, const std::string& path,
                     uint32_t idx, std::vector<Ram>* rams) {
  const size_t dot = path.rfind('.');
  if (dot == std::string::npos) return -1;
  const std::string scope = path.substr(0, dot);
  Ram r;
  r.we = find_var(ctx, top, scope + ".we_i");
  r.re = find_var(ctx, top, scope + ".re_i");
  r.waddr = find_var(ctx, top, scope + ".waddr_i");
  r.raddr = find_var(ctx, top, scope + ".raddr_i");
  if (!(r.we && r.re && r.waddr && r.raddr)) return -1;
  r.slot_site = {static_cast<int>(idx)};
  r.rep = idx;
  rams->push_back(r);
  return static_cast<int>(rams->size()) - 1;
}

// The ring of the slot RAM at site `idx` (dog_ring's g_slot[s].mem: the
// ring's ports are one scope up), found or added.
inline int ring_slot(VerilatedContext* ctx, const std::string& top, const std::string& path,
                     uint32_t idx, std::vector<Ram>* rams, std::map<std::string, int>* ring_of) {
  const size_t at = path.rfind(".g_slot[");
  if (at == std::string::npos) die("a RAM site outside a dog_ring");
  const std::string scope = path.substr(0, at);
  const uint32_t slot = static_cast<uint32_t>(strtoul(path.c_str() + at + 8, nullptr, 10));
  auto it = ring_of->find(scope);
  if (it == ring_of->end()) {
    Ram r;
    r.we = find_var(ctx, top, scope + ".we_i");
    r.wslot = find_var(ctx, top, scope + ".wslot_i");
    r.waddr = find_var(ctx, top, scope + ".waddr_i");
    r.re = find_var(ctx, top, scope + ".re_i");
    r.raddr = find_var(ctx, top, scope + ".raddr_i");
    if (!(r.we && r.wslot && r.waddr && r.re && r.raddr))
      die("the ports of %s are not visible", scope.c_str());
    r.rep = idx;
    rams->push_back(r);
    it = ring_of->emplace(scope, static_cast<int>(rams->size()) - 1).first;
  }
  Ram& r = (*rams)[it->second];
  if (r.slot_site.size() <= slot) r.slot_site.resize(slot + 1, -1);
  r.slot_site[slot] = static_cast<int>(idx);
  return it->second;
}

// The sites file against the model below `top`.  rings: the RAM sites are
// dog_ring slots; else a RAM site is a plain RAM.
inline void load_sites(const char* path, VerilatedContext* ctx, const std::string& top, bool rings,
                       std::vector<Site>* sites, std::vector<Ram>* rams) {
  FILE* f = fopen(path, "r");
  if (!f) die("cannot open the site file");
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
    s.counter = strchr(flags, 'c') != nullptr;
    s.width = static_cast<uint32_t>(strtoul(w, nullptr, 10));
    s.depth = static_cast<uint32_t>(strtoul(d, nullptr, 10));
    const VerilatedVar* vp = find_var(ctx, top, s.path);
    if (!vp) die("site %s is not visible in the model", s.path.c_str());
    const bool unpacked = vp->udims() > 0;
    const uint32_t depth = unpacked ? static_cast<uint32_t>(vp->elements(1)) : 1u;
    const bool packed = !unpacked && s.depth > 1 && vp->entBits() == s.width * s.depth;
    uint32_t inner = 1;  // values per element (inner unpacked dimensions)
    for (int d = 2; d <= vp->udims(); ++d) inner *= static_cast<uint32_t>(vp->elements(d));
    if (!packed && (vp->entBits() * inner != s.width || depth != s.depth))
      die("site %s is %u x %u in the model, %u x %u in the site table", s.path.c_str(),
          vp->entBits() * inner, depth, s.width, s.depth);
    s.data = static_cast<uint8_t*>(vp->datap());
    s.ent = packed ? 0 : vp->entSize() * inner;
    if (inner > 1) {
      s.sub_bits = static_cast<uint32_t>(vp->entBits());
      s.sub_bytes = vp->entSize();
    }
    s.bytes = vp->totalSize();
    const uint32_t idx = static_cast<uint32_t>(sites->size());
    // With rings, a RAM site is a dog_ring slot where its path says so (a block
    // may have plain RAMs beside its rings); a plain RAM is traced when its
    // ports are in its scope.
    const bool slot = rings && s.path.find(".g_slot[") != std::string::npos;
    if (unpacked && depth > 1)
      s.ram = slot ? ring_slot(ctx, top, s.path, idx, rams, &ring_of)
                   : plain_ram(ctx, top, s.path, idx, rams);
    std::vector<std::string> names;
    if (s.path.find('.') == std::string::npos) names.push_back("TOP." + s.path);
    while (const char* a = strtok(nullptr, " \n")) {
      names.push_back(a);
      if (!strchr(a, '.')) names.push_back(std::string("TOP.") + a);
    }
    for (const std::string& a : names) {
      const VerilatedVar* ap =
          a.rfind("TOP.", 0) == 0 ? top_port(ctx, a.substr(4)) : find_var(ctx, top, a);
      uint8_t* p = ap ? static_cast<uint8_t*>(ap->datap()) : nullptr;
      if (p && p != s.data && ap->totalSize() == s.bytes && ap->entBits() == vp->entBits() &&
          std::find(s.alias.begin(), s.alias.end(), p) == s.alias.end())
        s.alias.push_back(p);
    }
    sites->push_back(s);
  }
  fclose(f);
}

// Verilator stores every packed value little-endian from bit 0 (CData to
// QData, and VlWide's 32-bit words lowest first), the elements of an
// unpacked array back to back.
inline void flip(const Site& s, uint32_t word, uint32_t bit) {
  size_t abs = s.ent ? size_t(word) * s.ent * 8 + bit : size_t(word) * s.width + bit;
  if (s.sub_bits)  // value bit / sub_bits of the element, bit bit % sub_bits of it
    abs = size_t(word) * s.ent * 8 + size_t(bit / s.sub_bits) * s.sub_bytes * 8 + bit % s.sub_bits;
  const size_t at = abs / 8;
  const uint8_t mask = static_cast<uint8_t>(1u << (abs % 8));
  s.data[at] ^= mask;
  for (uint8_t* a : s.alias) a[at] ^= mask;
}

// ---- RAM accesses -------------------------------------------------------------

struct Access {
  uint64_t key;         // posedge << 1 | is_write
  uint32_t site, word;  // a read: the RAM's rep site; a write: the written site
};

// The golden run's RAM accesses, as the coming edge samples the ports; a read
// and a write of one word at one edge read the old word (read-first), so the
// read sorts first.  by_time: one list in time order (the pyramid's golden
// files); else one list a RAM, in RAM order (the other blocks').
class AccessTrace {
 public:
  AccessTrace(size_t rams, bool by_time) : by_time_(by_time), lists_(by_time ? 1 : rams) {}

  void record(const std::vector<Ram>& rams, uint64_t cycle) {
    const uint64_t edge = (cycle + 1) << 1;
    for (size_t i = 0; i < rams.size(); ++i) {
      const Ram& r = rams[i];
      std::vector<Access>& out = lists_[by_time_ ? 0 : i];
      if (read_small(r.re)) out.push_back({edge, r.rep, read_small(r.raddr)});
      if (read_small(r.we)) {
        const uint32_t slot = r.wslot ? read_small(r.wslot) : 0;
        if (slot < r.slot_site.size() && r.slot_site[slot] >= 0)
          out.push_back({edge | 1, static_cast<uint32_t>(r.slot_site[slot]), read_small(r.waddr)});
      }
    }
  }

  std::vector<Access> take() const {
    std::vector<Access> all;
    for (const std::vector<Access>& l : lists_) all.insert(all.end(), l.begin(), l.end());
    return all;
  }

 private:
  bool by_time_;
  std::vector<std::vector<Access>> lists_;
};

// The golden run's accesses by RAM word, for the question a RAM upset asks:
// what does the golden run do next with the word?
class WordAccess {
 public:
  // unaccessed_read: a RAM the golden run never accesses counts as read next
  // (the matching core and the front end decide only on RAMs the trace
  // saw); else as any word never accessed again.
  WordAccess(const std::vector<Site>& sites, const std::vector<Ram>& rams,
             const std::vector<Access>& accesses, bool unaccessed_read)
      : sites_(sites), rams_(rams), unaccessed_read_(unaccessed_read) {
    reads_.resize(sites.size());
    writes_.resize(sites.size());
    for (const Access& a : accesses) {
      auto& per_word = (a.key & 1) ? writes_[a.site] : reads_[a.site];
      if (per_word.empty()) per_word.resize(sites[a.site].depth);
      per_word[a.word].push_back(a.key >> 1);
    }
  }

  // The golden run's next access of RAM site `site`'s word after `cycle`
  // edges: 'R' read, 'W' write, 'N' none.
  char next(uint32_t site, uint32_t word, uint64_t cycle) const {
    const uint32_t rep = rams_[sites_[site].ram].rep;
    if (unaccessed_read_ && reads_[rep].empty() && writes_[site].empty()) return 'R';
    const uint64_t from = cycle + 1;
    auto first = [&](const std::vector<std::vector<uint64_t>>& per_word) {
      if (per_word.empty()) return UINT64_MAX;
      const std::vector<uint64_t>& e = per_word[word];
      const auto it = std::lower_bound(e.begin(), e.end(), from);
      return it == e.end() ? UINT64_MAX : *it;
    };
    const uint64_t r = first(reads_[rep]), w = first(writes_[site]);
    if (r == UINT64_MAX && w == UINT64_MAX) return 'N';
    return r <= w ? 'R' : 'W';  // read-first at one edge
  }

  // The RAM words at `cycle` for which same(site, word) is false: 0 when one
  // of them is read next (the difference reaches the design: run on), else
  // 'L' when one is never accessed again (latent), else 'C' (every one is
  // written before it is read: masked).  same() sees every word in order.
  template <class Same>
  char verdict(uint64_t cycle, Same same) const {
    bool frozen = false;
    for (uint32_t si = 0; si < sites_.size(); ++si) {
      const Site& s = sites_[si];
      if (s.ram < 0) continue;
      for (uint32_t w = 0; w < s.depth; ++w) {
        if (same(s, w)) continue;
        const char next_access = next(si, w, cycle);
        if (next_access == 'R') return 0;
        frozen |= next_access == 'N';
      }
    }
    return frozen ? 'L' : 'C';
  }

  // verdict() against RAM words kept as snapshot() wrote them.
  char verdict_snapshot(uint64_t cycle, const uint8_t* snap) const {
    size_t off = 0;
    return verdict(cycle, [&](const Site& s, uint32_t w) {
      const bool eq = memcmp(s.data + size_t(w) * s.ent, snap + off, s.ent) == 0;
      off += s.ent;
      return eq;
    });
  }

  // verdict() against RAM words kept as word_hashes() wrote them.
  char verdict_hashes(uint64_t cycle, const uint64_t* words) const {
    size_t i = 0;
    return verdict(cycle, [&](const Site& s, uint32_t w) {
      return hash_bytes(w, s.data + size_t(w) * s.ent, s.ent) == words[i++];
    });
  }

 private:
  const std::vector<Site>& sites_;
  const std::vector<Ram>& rams_;
  bool unaccessed_read_;
  std::vector<std::vector<std::vector<uint64_t>>> reads_, writes_;  // site -> word -> edges
};

// Every traced RAM's storage, appended in site order; the bytes appended.
inline size_t snapshot(const std::vector<Site>& sites, std::vector<uint8_t>& out) {
  const size_t before = out.size();
  for (const Site& s : sites)
    if (s.ram >= 0) out.insert(out.end(), s.data, s.data + size_t(s.depth) * s.ent);
  return out.size() - before;
}

// Per-word hashes of every traced RAM, appended in site order; the hashes appended.
inline size_t word_hashes(const std::vector<Site>& sites, std::vector<uint64_t>& out) {
  const size_t before = out.size();
  for (const Site& s : sites)
    if (s.ram >= 0)
      for (uint32_t w = 0; w < s.depth; ++w)
        out.push_back(hash_bytes(w, s.data + size_t(w) * s.ent, s.ent));
  return out.size() - before;
}

// ---- The bench and the golden file ----------------------------------------------

// The part of a block's bench the core drives: the model, its sites, the
// cycle count and, in the golden run, the access trace.
template <class Top>
struct Bench {
  std::unique_ptr<VerilatedContext> ctx{new VerilatedContext};
  std::unique_ptr<Top> top{new Top(ctx.get())};
  uint64_t cycle = 0;
  std::vector<Site> sites;
  std::vector<Ram> rams;
  bool recording = false;        // the golden run: record what faulty runs compare with
  AccessTrace* trace = nullptr;  // the golden run: the RAM accesses

  // Where the block's cycle has set its inputs and evaluated.
  void record_accesses() {
    if (trace) trace->record(rams, cycle);
  }

  // The sites' storage into hash h; skip_counters leaves out the correction
  // counters, skip_rams the traced RAMs (compared word by word instead).
  uint64_t hash_sites(uint64_t h, bool skip_counters, bool skip_rams) const {
    for (const Site& s : sites)
      if (!(skip_counters && s.counter) && !(skip_rams && s.ram >= 0))
        h = hash_bytes(h, s.data, s.bytes);
    return h;
  }

  // inject's ARG and the golden run, before the faults are read (a block
  // with either to take in hides this).
  template <class Golden>
  void prepare(const Golden&, const char*) {}
};

// What every golden file holds; a block's Golden adds its checkpoints and
// outputs.
struct GoldenBase {
  uint64_t cycles = 0, final_hash = 0, interval = 0;  // every golden header's first words
  std::vector<Access> accesses;

  void from_header(const uint64_t* header) {
    cycles = header[0];
    final_hash = header[1];
    interval = header[2];
  }
};

// A golden file being written: magic, u64 header words, then the block's
// arrays.
class GoldenWriter {
 public:
  GoldenWriter(const char* path, const char* magic, const uint64_t* header, size_t n)
      : f_(fopen(path, "wb")) {
    if (!f_) die("cannot write the golden file");
    fwrite(magic, 1, 8, f_);
    fwrite(header, 8, n, f_);
  }
  ~GoldenWriter() { fclose(f_); }
  GoldenWriter(const GoldenWriter&) = delete;
  GoldenWriter& operator=(const GoldenWriter&) = delete;

  template <class T>
  void put(const std::vector<T>& v) {
    fwrite(v.data(), sizeof(T), v.size(), f_);
  }
  FILE* file() const { return f_; }

 private:
  FILE* f_;
};

// A golden file being read: "not a KIND golden file" unless the magic and
// the header are there, "truncated KIND golden file" at done() if an array
// was short.  kind: "" or "front-end " etc.
class GoldenReader {
 public:
  GoldenReader(const char* path, const char* magic, uint64_t* header, size_t n, const char* kind)
      : f_(fopen(path, "rb")), kind_(kind) {
    if (!f_) die("cannot open the golden file");
    char got[8];
    if (!read_exact(f_, got, 8) || memcmp(got, magic, 8) != 0 || !read_exact(f_, header, 8 * n))
      bad();
  }
  GoldenReader(const GoldenReader&) = delete;
  GoldenReader& operator=(const GoldenReader&) = delete;

  [[noreturn]] void bad() const { die("not a %sgolden file", kind_); }

  // The next sizeof(T) * v.size() bytes into v (v sized by the header);
  // nothing once an array was short.
  template <class T>
  void get(std::vector<T>& v) {
    get(v.data(), sizeof(T) * v.size());
  }
  void get(void* p, size_t n) { ok_ = ok_ && read_exact(f_, p, n); }
  // v sized n, then read.
  template <class T>
  void take(std::vector<T>& v, uint64_t n) {
    v.resize(n);
    get(v);
  }
  bool ok() const { return ok_; }

  void done() {
    if (!ok_) die("truncated %sgolden file", kind_);
    fclose(f_);
  }

 private:
  FILE* f_;
  const char* kind_;
  bool ok_ = true;
};

// ---- The three modes --------------------------------------------------------------

struct Fault {
  uint64_t id;
  uint32_t site, word;
  std::vector<uint32_t> bits;
  uint64_t cycle;
};

inline std::vector<Fault> load_faults(const char* path, const std::vector<Site>& sites) {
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

// "R id status cycles" and the block's fields (`rest`, each after a space).
inline void report(const Fault& ft, const std::string& status, uint64_t cycles,
                   const std::string& rest) {
  printf("R %llu %s %llu%s\n", static_cast<unsigned long long>(ft.id), status.c_str(),
         static_cast<unsigned long long>(cycles), rest.c_str());
  fflush(stdout);
}

// The fields of a report that the block states for every fault alike: a run
// with the golden run's future and outputs (masked: state equal; latent: RAM
// words differ that are never accessed again), and a run with none (hang,
// crash, exit).
struct Tails {
  std::string masked, latent, failed;
};

// The block adapter B (a Bench<Top>) gives, besides its cycle:
//   kName, kTop, kRings (its RAM sites are dog_ring slots),
//   kUnaccessedRamRead (see WordAccess), kGoldenUsage, kInjectUsage (the
//   usage's tails), kInjectArgs (argc inject needs);
//   B(stim): stimulus loaded, reset done; bool step(): one cycle, true when
//   the workload is complete; settle(); state_hash();
//   Golden (a GoldenBase with checkpoints): checkpoint(g) every K cycles of
//   the golden run, finish_golden(g, path, frames) at its end,
//   static read_golden(path);
//   tails(g); watch(g): compare with the golden run from now on;
//   at_checkpoint(g, wa, k, ft): "" to run on, or the child's message;
//   result(g, ft): the child's message at completion.
// A child's message: "C cycles" or "L cycles" (the Tails' masked, latent),
// "H cycles" (hang), or "D cycles" and the report's fields.

// The child's message up the pipe, with its terminating NUL; the child ends.
[[noreturn]] inline void send_and_exit(int fd, const std::string& msg) {
  if (write(fd, msg.c_str(), msg.size() + 1) < 0) _exit(4);
  _exit(0);
}

// The child: flip, settle, run on, decide.  Settling recomputes every
// combinational signal on the struck state: the sites are public read-only
// (public_flat_rw would put all logic downstream of them in Verilator's
// input-combinational region, evaluated at every eval(): three times
// slower), so nothing re-evaluates after a write to their storage; the
// settle region Verilator runs at time zero (B::settle()) recomputes all
// combinational logic from the current state, flops untouched.
template <class B>
[[noreturn]] void child(B& b, const typename B::Golden& g, const WordAccess& wa, const Fault& ft,
                        uint64_t max_cycles, bool converge, int fd) {
  // The child's messages are the parent's to summarise (SIFTQUAL_FI_STDERR keeps them).
  const int devnull = getenv("SIFTQUAL_FI_STDERR") ? -1 : open("/dev/null", O_WRONLY);
  if (devnull >= 0) dup2(devnull, 2);
  for (uint32_t bit : ft.bits) flip(b.sites[ft.site], ft.word, bit);
  b.settle();
  b.watch(g);
  for (;;) {
    const bool done = b.step();
    if (converge && b.cycle % g.interval == 0) {
      const size_t k = b.cycle / g.interval - 1;
      if (k < g.checkpoints.size()) {
        const std::string msg = b.at_checkpoint(g, wa, k, ft);
        if (!msg.empty()) send_and_exit(fd, msg);
      }
    }
    if (done) break;
    if (b.cycle >= max_cycles) send_and_exit(fd, "H " + std::to_string(b.cycle));
  }
  send_and_exit(fd, b.result(g, ft));
}

// Which sites a flip reaches.  A site whose every name Verilator keeps as a
// copy (its storage is an internal temporary, e.g. a port-type conversion)
// loses the flip at the next settle; such a site is reported, and the
// builder makes it public_flat_rw, which makes the named variable the
// storage.
template <class B>
int run_check(const char* stim, const char* sites_path) {
  B b(stim);
  load_sites(sites_path, b.ctx.get(), B::kTop, B::kRings, &b.sites, &b.rams);
  for (int k = 0; k < 64; ++k) b.step();  // past reset and into the workload
  int lost = 0;
  for (const Site& s : b.sites) {
    const uint8_t before = s.data[0];
    flip(s, 0, 0);
    b.settle();
    const bool kept = s.data[0] != before;
    flip(s, 0, 0);
    b.settle();
    if (!kept) {
      printf("U %s\n", s.path.c_str());
      ++lost;
    }
  }
  if (B::kRings)
    printf("checked %zu sites (%zu rings), %d unreachable\n", b.sites.size(), b.rams.size(), lost);
  else
    printf("checked %zu sites, %d unreachable\n", b.sites.size(), lost);
  return 0;
}

template <class B>
int run_golden(const char* stim, const char* sites_path, const char* out, uint64_t interval,
               const char* frames_path) {
  B b(stim);
  load_sites(sites_path, b.ctx.get(), B::kTop, B::kRings, &b.sites, &b.rams);
  typename B::Golden g;
  g.interval = interval;
  AccessTrace trace(b.rams.size(), B::kRings);
  b.trace = &trace;
  b.recording = true;
  const uint64_t limit = 4000000000ULL;
  for (;;) {
    const bool done = b.step();
    if (b.cycle % interval == 0) b.checkpoint(g);
    if (done) break;
    if (b.cycle >= limit) die("the golden run does not complete");
  }
  g.cycles = b.cycle;
  g.final_hash = b.state_hash();
  b.trace = nullptr;
  g.accesses = trace.take();
  return b.finish_golden(g, out, frames_path);
}

template <class B>
int run_inject(const char* stim, const char* sites_path, const char* golden_path,
               const char* faults_path, uint64_t max_cycles, bool converge, const char* arg) {
  B b(stim);
  load_sites(sites_path, b.ctx.get(), B::kTop, B::kRings, &b.sites, &b.rams);
  const typename B::Golden g = B::read_golden(golden_path);
  b.prepare(g, arg);
  const std::vector<Fault> faults = load_faults(faults_path, b.sites);
  // A RAM word reaches the design only through its read port, so an upset
  // in it changes nothing until the word is next read: if the golden run
  // writes it first the upset is masked, if it never touches it again the
  // upset is latent, both exactly, without running anything (REQ-FI-5 (c)).
  // Only a word read next is simulated.
  const WordAccess wa(b.sites, b.rams, g.accesses, B::kUnaccessedRamRead);
  const Tails tails = b.tails(g);
  size_t next = 0;
  bool done = false;
  while (next < faults.size()) {
    // Faults at or beyond the end of the workload strike the idle block.
    while (next < faults.size() && (faults[next].cycle == b.cycle || done)) {
      const Fault& ft = faults[next++];
      if (converge && b.sites[ft.site].ram >= 0) {
        const char na = wa.next(ft.site, ft.word, ft.cycle);
        if (na == 'N') {
          report(ft, "done", g.cycles, tails.latent);
          continue;
        }
        if (na == 'W') {
          report(ft, "done", ft.cycle, tails.masked);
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
        child(b, g, wa, ft, max_cycles, converge, fds[1]);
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
      const uint64_t cyc = msg.size() > 2 ? strtoull(msg.c_str() + 2, nullptr, 10) : 0;
      if (WIFSIGNALED(status)) {
        report(ft, "crash:" + std::to_string(WTERMSIG(status)), 0, tails.failed);
      } else if (WEXITSTATUS(status) != 0 || msg.empty()) {
        report(ft, "exit:" + std::to_string(WEXITSTATUS(status)), 0, tails.failed);
      } else if (msg[0] == 'C' || msg[0] == 'L') {
        report(ft, "done", cyc, msg[0] == 'C' ? tails.masked : tails.latent);
      } else if (msg[0] == 'H') {
        report(ft, "hang", cyc, tails.failed);
      } else {
        const size_t sp = msg.find(' ', 2);
        report(ft, "done", cyc, sp == std::string::npos ? "" : msg.substr(sp));
      }
    }
    if (next >= faults.size()) break;
    if (!done)
      done = b.step();
    else
      ++b.cycle;  // past the end: the idle block's state does not change
  }
  return 0;
}

// The harness's main(): the mode from the command line.
template <class B>
int run(int argc, char** argv) {
  harness = B::kName;
  Verilated::commandArgs(1, argv);
  if (argc >= 6 && strcmp(argv[1], "golden") == 0)
    return run_golden<B>(argv[2], argv[3], argv[4], strtoull(argv[5], nullptr, 10),
                         argc >= 7 ? argv[6] : nullptr);
  if (argc >= 4 && strcmp(argv[1], "check") == 0) return run_check<B>(argv[2], argv[3]);
  if (argc >= B::kInjectArgs && strcmp(argv[1], "inject") == 0)
    return run_inject<B>(argv[2], argv[3], argv[4], argv[5], strtoull(argv[6], nullptr, 10),
                         strcmp(argv[7], "1") == 0, argc >= 9 ? argv[8] : nullptr);
  fprintf(stderr,
          "usage: %s check STIM SITES | golden STIM SITES GOLDEN K%s | inject STIM SITES GOLDEN "
          "FAULTS MAX_CYCLES CONVERGE%s\n",
          argv[0], B::kGoldenUsage, B::kInjectUsage);
  return 2;
}

}  // namespace sq::fi

#endif  // FI_CORE_H_
