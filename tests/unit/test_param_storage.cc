// Two-copy flash storage of the parameter set (params/storage.h) on a
// simulated NOR flash that loses power after every possible number of
// operations: after each cut, boot must yield exactly the old set or
// exactly the new one (never a corrupt or mixed set, never the defaults
// while a valid copy existed). Also CRC and layout rejection, the
// defaults fallback, and sequence wrap-around.
#include <cstdint>
#include <cstring>
#include <vector>

#include "aquaservo/params/storage.h"
#include "check.h"

using namespace aquaservo::params;

namespace {

// NOR flash of two sectors: erase sets all ones, programming can only
// clear bits (new = old & value). A power budget counts operations (one
// per erase, one per word); the operation that exhausts it is torn: an
// erase leaves only a prefix erased, a word keeps some of the bits it
// should have cleared (chosen by a seeded pattern). Afterwards every
// operation fails and changes nothing, as on a dead supply.
class CutFlash {
 public:
  static constexpr std::uint32_t kWords = 256;  // a small sector; the record is 61 words

  CutFlash() {
    for (auto& s : mem_)
      for (auto& w : s) w = 0xFFFFFFFFu;
  }

  void arm(long budget, std::uint32_t tear_pattern) {
    budget_ = budget;
    tear_ = tear_pattern;
  }
  void disarm() { budget_ = -1; }
  long operations() const { return ops_; }

  bool erase_slot(std::uint32_t slot) {
    if (!spend()) return false;
    const std::uint32_t upto = torn_ ? (tear_ % kWords) : kWords;
    for (std::uint32_t i = 0; i < upto; ++i) mem_[slot][i] = 0xFFFFFFFFu;
    return !torn_;
  }
  bool program_word(std::uint32_t slot, std::uint32_t index, std::uint32_t word) {
    if (!spend()) return false;
    std::uint32_t& cell = mem_[slot][index];
    // A torn program clears only some of the bits it should.
    const std::uint32_t target = cell & word;
    cell = torn_ ? target | (cell & ~word & tear_) : target;
    return !torn_;
  }
  std::uint32_t read_word(std::uint32_t slot, std::uint32_t index) const { return mem_[slot][index]; }
  void poke(std::uint32_t slot, std::uint32_t index, std::uint32_t v) { mem_[slot][index] = v; }

 private:
  // True when the operation may run; the one that uses up the budget runs torn.
  bool spend() {
    if (dead_) return false;
    ++ops_;
    torn_ = false;
    if (budget_ >= 0) {
      if (budget_ == 0) {
        dead_ = true;
        return false;
      }
      if (--budget_ == 0) {
        torn_ = true;
        dead_ = true;
      }
    }
    return true;
  }

  std::uint32_t mem_[2][kWords]{};
  long budget_ = -1;
  long ops_ = 0;
  std::uint32_t tear_ = 0;
  bool torn_ = false;
  bool dead_ = false;
};
static_assert(FlashDriver<CutFlash>);

bool same_set(const ParamSet& a, const ParamSet& b) {
  for (const auto& f : kFields) {
    const double x = get(a, f), y = get(b, f);
    if (std::memcmp(&x, &y, sizeof x) != 0) return false;
  }
  return true;
}

ParamSet variant(int n) {
  ParamSet p = kDefaults;
  p.plant_wn_rad_s = 150.0 + n;
  p.plant_kqa_m_per_s_per_v = 0.01 + 1e-4 * n;
  p.design_kp_v_per_m = 2000.0 + 100.0 * n;
  p.valve_sign = n % 2 ? -1.0 : 1.0;
  p.design_estimator = static_cast<std::uint8_t>(n % 3);
  return p;
}

// Writes `next` over a flash holding the history `before` (each stored
// completely, in order), cutting power after every operation count from 0
// to the full write, with several tear patterns. Returns the write's length.
long cut_everywhere(const std::vector<ParamSet>& before, const ParamSet& next) {
  // The uncut write's length.
  CutFlash probe;
  for (const auto& p : before) CHECK(store(probe, p) == StoreResult::kOk);
  const long start = probe.operations();
  CHECK(store(probe, next) == StoreResult::kOk);
  const long length = probe.operations() - start;
  const std::uint32_t patterns[] = {0x00000000u, 0xFFFFFFFFu, 0xA5A5A5A5u, 0x0F0F0F0Fu, 0x12345678u};
  // budget b: b - 1 operations complete, the b-th is torn; b = length + 1
  // lets the whole write complete.
  for (long cut = 0; cut <= length + 1; ++cut)
    for (std::uint32_t tear : patterns) {
      CutFlash f;
      for (const auto& p : before) CHECK(store(f, p) == StoreResult::kOk);
      f.arm(cut, tear);
      const StoreResult r = store(f, next);
      f.disarm();
      const Loaded boot = load(f);  // power back: boot
      const bool is_new = boot.source != Source::kDefaults && same_set(boot.set, next);
      const bool is_old = before.empty() ? boot.source == Source::kDefaults && same_set(boot.set, kDefaults)
                                         : boot.source != Source::kDefaults && same_set(boot.set, before.back());
      if (!(is_new || is_old) || (r == StoreResult::kOk && !is_new)) {
        std::fprintf(stderr, "cut after %ld of %ld ops (tear %08x): source %d, new %d old %d\n", cut,
                     length, tear, static_cast<int>(boot.source), is_new, is_old);
        CHECK(false);
      }
      // Before the commit word (the last operation) is even started, the
      // old set; a torn commit may show either; a complete write the new.
      if (cut < length) CHECK(is_old);
      if (cut == length + 1) CHECK(r == StoreResult::kOk && is_new);
    }
  return length;
}

void test_power_cuts() {
  // Empty flash -> first set; one copy -> second; both copies -> third and
  // fourth (the older slot is overwritten each time, the newest kept).
  long total = 0;
  std::vector<ParamSet> history;
  for (int n = 0; n < 4; ++n) {
    total += cut_everywhere(history, variant(n));
    history.push_back(variant(n));
  }
  // Each write is one erase plus kRecordWords programs.
  CHECK(total == 4 * (1 + static_cast<long>(kRecordWords)));
  std::printf("record %zu words; power cut at every one of the %zu operations of a write (and "
              "before the first), 5 tear patterns, 4 writes: every boot gave the old or the new set\n",
              kRecordWords, kRecordWords + 1);
}

// After a torn write, the next complete write lands and boots.
void test_recovery_after_cut() {
  CutFlash f;
  CHECK(store(f, variant(1)) == StoreResult::kOk);
  f.arm(20, 0xA5A5A5A5u);
  CHECK(store(f, variant(2)) != StoreResult::kOk);
  f.disarm();
  CutFlash g;  // power cycled: a fresh driver over the same cells
  for (std::uint32_t s = 0; s < 2; ++s)
    for (std::uint32_t i = 0; i < CutFlash::kWords; ++i) g.poke(s, i, f.read_word(s, i));
  CHECK(same_set(load(g).set, variant(1)));
  CHECK(store(g, variant(3)) == StoreResult::kOk);
  const Loaded b = load(g);
  CHECK(same_set(b.set, variant(3)) && b.seq == 2);
}

void test_rejections() {
  CutFlash f;
  Loaded l = load(f);
  CHECK(l.source == Source::kDefaults && same_set(l.set, kDefaults) && l.seq == 0);
  CHECK(store(f, variant(1)) == StoreResult::kOk);  // slot 0, seq 1
  CHECK(store(f, variant(2)) == StoreResult::kOk);  // slot 1, seq 2
  l = load(f);
  CHECK(l.source == Source::kSlot1 && l.seq == 2 && same_set(l.set, variant(2)));
  // One flipped payload bit in the newest copy: the CRC rejects it.
  f.poke(1, 10, f.read_word(1, 10) ^ 0x00000100u);
  l = load(f);
  CHECK(l.source == Source::kSlot0 && same_set(l.set, variant(1)));
  // Both broken: the defaults, flagged.
  f.poke(0, kRecordWords - 1, f.read_word(0, kRecordWords - 1) ^ 1u);
  CHECK(load(f).source == Source::kDefaults);
  // A record with a valid CRC but a value out of range is refused too.
  ParamSet bad = variant(1);
  bad.plant_wn_rad_s = 5.0;  // below 10 rad/s
  Record r = encode_record(kDefaults, 7);
  const auto bits = std::bit_cast<std::uint64_t>(bad.plant_wn_rad_s);
  const std::size_t wn = find_field("plant.wn_rad_s");
  r.w[4 + 2 * wn] = static_cast<std::uint32_t>(bits);
  r.w[5 + 2 * wn] = static_cast<std::uint32_t>(bits >> 32);
  r.w[kRecordWords - 1] = crc32_words(r.w + 1, kRecordWords - 2);
  CHECK(!decode_record(r).valid);
  CHECK(decode_record(encode_record(variant(2), 9)).valid);
  // Another field table (layout hash) or version: refused.
  Record other = encode_record(variant(2), 9);
  other.w[3] ^= 1u;
  other.w[kRecordWords - 1] = crc32_words(other.w + 1, kRecordWords - 2);
  CHECK(!decode_record(other).valid);
  // store() refuses an invalid set and writes nothing.
  CutFlash e;
  CHECK(store(e, bad) == StoreResult::kInvalidSet && e.operations() == 0);
}

void test_sequence_wrap() {
  CHECK(newer(1u, 0xFFFFFFFFu));
  CHECK(!newer(0xFFFFFFFFu, 1u));
  CutFlash f;
  Record a = encode_record(variant(1), 0xFFFFFFFFu), b = encode_record(variant(2), 0u);
  for (std::uint32_t i = 0; i < kRecordWords; ++i) {
    f.poke(0, i, a.w[i]);
    f.poke(1, i, b.w[i]);
  }
  CHECK(load(f).source == Source::kSlot1);  // 0 follows 0xFFFFFFFF
}

}  // namespace

int main() {
  test_power_cuts();
  test_recovery_after_cut();
  test_rejections();
  test_sequence_wrap();
  return aquaservo::test::finish("test_param_storage");
}
