// C side of the fast transport: the queues between Python (ctypes) and the
// DPI-C calls of uvm_env/fastpath/sv/match_tb_top.sv.
//
// Compiled into the Verilator executable and linked with -rdynamic, so the
// one copy of this state lives in the simulator process and Python reaches
// it with ctypes.CDLL(None); there is no shared library that could be loaded
// twice.  sq_instance() lets a test check that both sides see the same data.
// All calls happen on the simulator's single thread (cocotb runs Python
// inside VPI callbacks), so nothing here needs a lock.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <deque>
#include <vector>

#include "svdpi.h"

namespace {

constexpr int kRecordBytes = 225;  // one 1800-bit kp_data word, MSB first
// Kind byte, the KP score (u16, little-endian), then the word.
constexpr int kBeatBytes = 1 + 2 + kRecordBytes;

struct Beat {
  uint8_t kind;
  uint16_t score;
  uint8_t data[kRecordBytes];
  uint64_t barrier;  // register ops queued before this beat
};

struct RegOp {
  int we;
  int addr;
  uint32_t wdata;
};

// xorshift64*, the plain harness's generator: the same seeds give the same
// kind of pattern in both benches.
struct Rng {
  uint64_t s = 1;
  uint32_t next() {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return static_cast<uint32_t>((s * 2685821657736338717ULL) >> 32);
  }
};

struct State {
  std::deque<Beat> kp_q;
  bool kp_inflight = false;
  uint64_t kp_pushed = 0, kp_accepted = 0;

  std::vector<uint8_t> eth_cur;
  std::deque<std::vector<uint8_t>> eth_done;
  uint64_t eth_frames = 0, eth_cuts = 0;
  uint32_t stall = 0;
  Rng rng;

  std::deque<RegOp> reg_q;
  uint64_t reg_queued = 0, reg_issued = 0, reads_queued = 0;
  std::vector<uint32_t> reg_results;

  uint64_t dpi_calls = 0;
};

State g;

}  // namespace

extern "C" {

// ---- DPI-C (called from match_tb_top) ---------------------------------------

int sq_kp_next(int fire, int* kind, int* score, svBitVecVal* data) {
  ++g.dpi_calls;
  if (fire) {
    ++g.kp_accepted;
    g.kp_inflight = false;
  }
  if (g.kp_q.empty()) return -1;
  const Beat& b = g.kp_q.front();
  if (g.reg_issued < b.barrier) return 0;
  *kind = b.kind;
  *score = b.score;
  // Big-endian bytes into 32-bit words, word 0 = bits 31..0.
  constexpr int kWords = (kRecordBytes * 8 + 31) / 32;
  for (int w = 0; w < kWords; ++w) data[w] = 0;
  for (int k = 0; k < kRecordBytes; ++k) {
    const int bit = (kRecordBytes - 1 - k) * 8;
    data[bit / 32] |= static_cast<svBitVecVal>(b.data[k]) << (bit % 32);
  }
  g.kp_q.pop_front();
  g.kp_inflight = true;
  return 1;
}

int sq_eth_byte(int data, int last) {
  ++g.dpi_calls;
  g.eth_cur.push_back(static_cast<uint8_t>(data));
  if (!last) return 0;
  g.eth_done.push_back(std::move(g.eth_cur));
  g.eth_cur = std::vector<uint8_t>();
  ++g.eth_frames;
  return 1;
}

int sq_eth_ready() {
  ++g.dpi_calls;
  return g.stall == 0 || (g.rng.next() % 100) >= g.stall;
}

void sq_reset_cycle() {
  ++g.dpi_calls;
  if (!g.eth_cur.empty()) ++g.eth_cuts;
  g.eth_cur.clear();
  g.kp_inflight = false;  // the tb top withdraws kp_valid in reset
}

int sq_reg_next(int* we, int* addr, int* wdata) {
  ++g.dpi_calls;
  if (g.reg_q.empty()) return 0;
  const RegOp op = g.reg_q.front();
  g.reg_q.pop_front();
  *we = op.we;
  *addr = op.addr;
  *wdata = static_cast<int>(op.wdata);
  ++g.reg_issued;
  return 1;
}

void sq_reg_result(int rdata) {
  ++g.dpi_calls;
  g.reg_results.push_back(static_cast<uint32_t>(rdata));
}

// ---- ctypes (called from uvm_env/fastpath/bridge.py) -------------------------

// The state's address: equal from every caller in one process.
const void* sq_instance() { return &g; }
uint64_t sq_dpi_calls() { return g.dpi_calls; }

// Everything back to empty (a new test in the same simulator process).
void sq_clear() {
  const uint64_t calls = g.dpi_calls;
  g = State();
  g.dpi_calls = calls;
}

// n beats of kBeatBytes each: kind, score (u16 little-endian), then the
// 225-byte data word MSB first.
void sq_kp_push(const uint8_t* buf, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* beat = buf + i * kBeatBytes;
    Beat b;
    b.kind = beat[0];
    b.score = static_cast<uint16_t>(beat[1] | (beat[2] << 8));
    std::memcpy(b.data, beat + 3, kRecordBytes);
    b.barrier = g.reg_queued;
    g.kp_q.push_back(b);
  }
  g.kp_pushed += n;
}

// Beats queued or offered but not yet accepted by the DUT.
uint64_t sq_kp_pending() { return g.kp_q.size() + (g.kp_inflight ? 1 : 0); }
uint64_t sq_kp_accepted() { return g.kp_accepted; }

void sq_eth_set_stall(uint32_t percent, uint32_t seed) {
  g.stall = percent > 100 ? 100 : percent;
  g.rng.s = seed * 0x9E3779B97F4A7C15ULL + 1;
}

uint64_t sq_eth_pending() { return g.eth_done.size(); }
uint64_t sq_eth_frames() { return g.eth_frames; }
uint64_t sq_eth_cuts() { return g.eth_cuts; }

// Length of the oldest complete frame, -1 when there is none.
int64_t sq_eth_front_len() {
  return g.eth_done.empty() ? -1 : static_cast<int64_t>(g.eth_done.front().size());
}

// Copies the oldest frame into buf (cap bytes) and drops it; its length, -1 if none
// or too small a buffer.
int64_t sq_eth_pop(uint8_t* buf, size_t cap) {
  if (g.eth_done.empty() || g.eth_done.front().size() > cap) return -1;
  const std::vector<uint8_t>& f = g.eth_done.front();
  const int64_t n = static_cast<int64_t>(f.size());
  std::memcpy(buf, f.data(), f.size());
  g.eth_done.pop_front();
  return n;
}

// Queues a write (we = 1) or a read (we = 0).  Returns the read's result
// index (its position among all reads since sq_clear()), kept here so every
// Python caller in the process agrees on it.
uint64_t sq_reg_push(int we, int addr, uint32_t wdata) {
  g.reg_q.push_back(RegOp{we, addr, wdata});
  ++g.reg_queued;
  return we ? g.reads_queued : g.reads_queued++;
}

uint64_t sq_reg_results() { return g.reg_results.size(); }
uint32_t sq_reg_result_at(uint64_t i) { return i < g.reg_results.size() ? g.reg_results[i] : 0; }

}  // extern "C"
