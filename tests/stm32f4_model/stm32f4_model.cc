// The STM32F407 register model (stm32f4_model.h). Register layouts and
// reset values from RM0090 rev 19; sections named where a rule is used.
#include "stm32f4_model.h"

#include <algorithm>
#include <cstdio>
#include <memory>

#include "aquaservo/hal/stm32f4_mmio.h"

namespace aquaservo::stm32model {
namespace {

constexpr std::uintptr_t kRcc = 0x40023800, kFlash = 0x40023C00, kPwr = 0x40007000;
constexpr std::uintptr_t kGpio[3] = {0x40020000, 0x40020400, 0x40020800};
constexpr std::uintptr_t kTim2 = 0x40000000, kDac = 0x40007400, kIwdg = 0x40003000;
constexpr std::uintptr_t kUsart2 = 0x40004400, kSpi1 = 0x40013000, kAdc1 = 0x40012000;
constexpr std::uintptr_t kDma[2] = {0x40026000, 0x40026400};
constexpr std::uintptr_t kNvic = 0xE000E100, kDwt = 0xE0001000, kDemcr = 0xE000EDFC;
constexpr std::uintptr_t kFlashMem = 0x08000000;
constexpr std::uint32_t kTcif = 1u << 5, kHtif = 1u << 4, kTeif = 1u << 3;

// Flag offset of a stream in LISR/HISR (10.5.1): 0, 6, 16, 22.
constexpr unsigned flag_shift(unsigned s) { return (s % 4 == 0) ? 0 : (s % 4 == 1) ? 6 : (s % 4 == 2) ? 16 : 22; }

// Sector base and size (3.3, table 5): 4 x 16 KiB, 64 KiB, 7 x 128 KiB.
std::uint32_t sector_base(unsigned s) {
  return s < 4 ? s * 0x4000u : s == 4 ? 0x10000u : (s - 4) * 0x20000u;
}
std::uint32_t sector_size(unsigned s) { return s < 4 ? 0x4000u : s == 4 ? 0x10000u : 0x20000u; }

}  // namespace

Model& model() {
  static Model m;
  return m;
}

void Model::power_on() {
  // Everything but the test controls back to reset, flash erased.
  const Model keep = *this;
  *this = Model{};
  lsi_hz = keep.lsi_hz;
  hse_hz = keep.hse_hz;
  hse_fails = keep.hse_fails;
  adc_code = keep.adc_code;
  ssi_word = keep.ssi_word;
  flash_times = keep.flash_times;
  handlers = keep.handlers;
  adc_sequence = keep.adc_sequence;
  adc_source = keep.adc_source;
  flash_.fill(0xFFFFFFFFu);
  rcc_cr_ = 0x83;                 // HSION | HSIRDY
  rcc_pllcfgr_ = 0x24003010;
  rcc_csr_ = 0x0E000000;          // BORRSTF | PINRSTF | PORRSTF
  gpio_[0].moder = 0xA8000000;    // PA13/14/15 debug
  gpio_[1].moder = 0x00000280;    // PB3/4 debug
  gpio_[0].pupdr = 0x64000000;
  gpio_[1].pupdr = 0x00000100;
  for (auto& p : forced_) p.fill(-1);
}

void Model::reset(char kind) {
  auto flash = std::make_unique<std::array<std::uint32_t, 256 * 1024>>(flash_);
  const std::uint32_t csr = rcc_csr_, optcr = fl_optcr_ | 1u;  // option bytes persist
  power_on();
  flash_ = *flash;
  fl_optcr_ = optcr;
  std::uint32_t f = 1u << 26;  // PINRSTF: every internal reset drives NRST
  if (kind == 'w') f |= 1u << 29;
  if (kind == 'b') f |= 1u << 25;  // BORRSTF alone (a power-on sets PORRSTF as well)
  rcc_csr_ = (csr & 0xFE000000u) | f;  // flags stay until RMVF
}

std::uint32_t Model::sysclk_hz() const {
  const std::uint32_t sws = (rcc_cfgr_ >> 2) & 3;
  if (sws == 1) return static_cast<std::uint32_t>(hse_hz);
  if (sws == 2) {
    const double src = (rcc_pllcfgr_ & (1u << 22)) ? hse_hz : 16e6;
    const std::uint32_t m = rcc_pllcfgr_ & 0x3F, n = (rcc_pllcfgr_ >> 6) & 0x1FF,
                        p = 2 * (((rcc_pllcfgr_ >> 16) & 3) + 1);
    return static_cast<std::uint32_t>(src / m * n / p);
  }
  return 16000000;
}
std::uint32_t Model::hclk_hz() const {
  const std::uint32_t h = (rcc_cfgr_ >> 4) & 0xF;
  static constexpr std::uint32_t kDiv[8] = {2, 4, 8, 16, 64, 128, 256, 512};
  return h < 8 ? sysclk_hz() : sysclk_hz() / kDiv[h - 8];
}
static std::uint32_t apb_div(std::uint32_t p) { return p < 4 ? 1 : 2u << (p - 4); }
std::uint32_t Model::pclk1_hz() const { return hclk_hz() / apb_div((rcc_cfgr_ >> 10) & 7); }
std::uint32_t Model::pclk2_hz() const { return hclk_hz() / apb_div((rcc_cfgr_ >> 13) & 7); }
std::uint32_t Model::tim2_clk_hz() const {
  return apb_div((rcc_cfgr_ >> 10) & 7) == 1 ? pclk1_hz() : 2 * pclk1_hz();
}
std::uint64_t Model::core_units() const { return std::max<std::uint64_t>(1, kUnitsPerSecond / hclk_hz()); }

std::uint32_t Model::flash_word(std::uint32_t address) const { return flash_[(address - kFlashMem) / 4]; }
std::uint64_t Model::entries(unsigned irq) const {
  const auto it = entries_.find(irq);
  return it == entries_.end() ? 0 : it->second;
}

std::uint32_t Model::address_of(const volatile void* p) {
  auto it = std::find(pointers_.begin(), pointers_.end(), p);
  if (it == pointers_.end()) it = pointers_.insert(pointers_.end(), p);
  return 0x20000000u + 0x10000u * static_cast<std::uint32_t>(it - pointers_.begin());
}
void* Model::host_pointer(std::uint32_t bus) {
  const std::uint32_t k = (bus - 0x20000000u) >> 16;
  if (bus < 0x20000000u || k >= pointers_.size()) return nullptr;
  return const_cast<char*>(static_cast<const volatile char*>(pointers_[k])) + (bus & 0xFFFFu);
}

// ---- time ----

void Model::advance_units(std::uint64_t u) {
  run_to(now_ + u);
  take_interrupts();
}

void Model::uart_receive(std::uint8_t b) {
  rx_line_.push_back(b);
  if (us_next_rx_ == ~0ull) {
    const std::uint64_t byte_units = us_brr_ ? kUnitsPerSecond * 10 * us_brr_ / pclk1_hz() : 29170;
    us_next_rx_ = now_ + byte_units;
  }
}

// Runs the events up to t in time order, taking interrupts as they come
// (none while a handler runs: one priority level).
void Model::run_to(std::uint64_t t) {
  for (;;) {
    std::uint64_t next = t;
    // TIM2 update
    std::uint64_t tim_next = ~0ull;
    if (tim2_cr1_ & 1) {
      const std::uint64_t per_count = kUnitsPerSecond * (tim2_psc_active_ + 1ull) / tim2_clk_hz();
      tim_next = tim2_next_count_ + per_count * (static_cast<std::uint64_t>(tim2_arr_) + 1 - tim2_cnt_);
      next = std::min(next, tim_next);
    }
    next = std::min({next, adc_next_done_, spi_next_done_, us_next_rx_});
    if (fl_busy_until_ > now_) next = std::min(next, fl_busy_until_);
    std::uint64_t wd = ~0ull;
    if (iwdg_running_ && !watchdog_expired) {
      const double div = 4.0 * (1u << iwdg_pr_);
      wd = iwdg_time_ + static_cast<std::uint64_t>((iwdg_count_ + 1.0) * div / lsi_hz * kUnitsPerSecond);
      next = std::min(next, wd);
    }
    if (next < now_) next = now_;
    now_ = next;
    if (wd <= now_) {
      watchdog_expired = true;
      watchdog_expired_units = now_;
      std::fprintf(stderr, "model: IWDG expired at %.6f s\n", now_s());
    }
    if (tim_next <= now_) {
      // Update event: CNT back to 0, UIF, TRGO (MMS = update) to the ADC.
      tim2_cnt_ = 0;
      tim2_next_count_ = now_;
      tim2_psc_active_ = tim2_psc_;
      tim2_sr_ |= 1;
      if (((tim2_cr2_ >> 4) & 7) == 2) adc_trigger();
    }
    if (adc_next_done_ <= now_) {
      adc_next_done_ = ~0ull;
      adc_dr_ = next_conversion();
      adc_sr_ |= 2;  // EOC
      if ((adc_cr2_ & (1u << 8)) != 0) dma_write(0 + 8, static_cast<std::uint16_t>(adc_dr_));
      else if (adc_sr_ & 2) adc_sr_ |= 1u << 5;
      if (--adc_remaining_ > 0) {
        static constexpr std::uint32_t kSmp[8] = {3, 15, 28, 56, 84, 112, 144, 480};
        const std::uint32_t adc_hz = pclk2_hz() / (2 * (((adc_ccr_ >> 16) & 3) + 1));
        adc_next_done_ = now_ + kUnitsPerSecond * (kSmp[(adc_smpr2_ >> 3) & 7] + 12) / adc_hz;
      } else {
        ++adc_sequences;
      }
    }
    if (spi_next_done_ <= now_) {
      spi_next_done_ = ~0ull;
      const std::uint32_t w = spi_word_index_ == 0 ? ssi_word >> 16 : ssi_word & 0xFFFF;
      spi_word_index_ = (spi_word_index_ + 1) % 2;
      spi_dr_rx_ = w;
      if ((spi_cr2_ & 1) && (dma_[1][2].cr & 1)) {
        dma_write(2 + 8, static_cast<std::uint16_t>(w));  // the DMA reads DR at once
      } else {
        if (spi_sr_ & 1) spi_sr_ |= 1u << 6;  // OVR
        spi_sr_ |= 1;
      }
      if (--spi_words_queued_ > 0) spi_start_word();
    }
    if (us_next_rx_ <= now_) {
      const std::uint8_t b = rx_line_.front();
      rx_line_.pop_front();
      const bool rx_on = (us_cr1_ & (1u << 13)) && (us_cr1_ & (1u << 2));
      if (!rx_on) ++uart_bytes_lost;
      else if ((us_cr3_ & (1u << 6)) && (dma_[0][5].cr & 1)) dma_write(5, b);
      else if (us_sr_ & (1u << 5)) { us_sr_ |= 1u << 3; ++uart_bytes_lost; }
      else { us_dr_ = b; us_sr_ |= 1u << 5; }
      const std::uint64_t byte_units = us_brr_ ? kUnitsPerSecond * 10 * us_brr_ / pclk1_hz() : 29170;
      us_next_rx_ = rx_line_.empty() ? ~0ull : now_ + byte_units;
    }
    if (fl_busy_until_ != 0 && fl_busy_until_ <= now_) {
      fl_busy_until_ = 0;
      fl_sr_ &= ~(1u << 16);
      if (pending_erase_sector_ >= 0) erase_sector(static_cast<unsigned>(pending_erase_sector_));
      pending_erase_sector_ = -1;
    }
    // An interrupt is taken when it arrives (between two accesses of the
    // code it preempts), not only at the next access.
    if (!in_handler_) take_interrupts();
    if (now_ >= t) break;
  }
  // SPI with TX DMA: keep the transmit side fed.
  for (int i = 0; i < 2 && (spi_cr2_ & 2) && (dma_[1][3].cr & 1) && spi_words_queued_ < 2 && (spi_cr1_ & 64); ++i) {
    dma_write(3 + 8, 0);
    ++spi_words_queued_;
    if (spi_words_queued_ == 1) { spi_word_index_ = 0; spi_start_word(); }
  }
}

void Model::spi_start_word() {
  const std::uint32_t br = (spi_cr1_ >> 3) & 7;
  const std::uint32_t hz = pclk2_hz() / (2u << br);
  spi_next_done_ = now_ + kUnitsPerSecond * 16 / hz;
}

void Model::adc_trigger() {
  const bool armed = (adc_cr2_ & 1) && ((adc_cr2_ >> 28) & 3) == 1 && ((adc_cr2_ >> 24) & 0xF) == 6;
  if (!armed || adc_remaining_ > 0) return;
  adc_remaining_ = static_cast<int>(((adc_sqr1_ >> 20) & 0xF) + 1);
  static constexpr std::uint32_t kSmp[8] = {3, 15, 28, 56, 84, 112, 144, 480};
  const std::uint32_t adc_hz = pclk2_hz() / (2 * (((adc_ccr_ >> 16) & 3) + 1));
  adc_next_done_ = now_ + kUnitsPerSecond * (kSmp[(adc_smpr2_ >> 3) & 7] + 12) / adc_hz;
}

// The race tests: the running sequence's remaining conversions all land now.
void Model::adc_complete_sequence() {
  const int n = static_cast<int>(((adc_sqr1_ >> 20) & 0xF) + 1);
  if (adc_remaining_ == 0) adc_remaining_ = n;
  while (adc_remaining_ > 0) {
    const std::uint16_t c = next_conversion();
    if (adc_cr2_ & (1u << 8)) dma_write(0 + 8, c);
    --adc_remaining_;
  }
  adc_next_done_ = ~0ull;
  ++adc_sequences;
}

std::uint16_t Model::next_conversion() {
  const int n = static_cast<int>(((adc_sqr1_ >> 20) & 0xF) + 1);
  const int i = n - adc_remaining_;
  if (adc_source) return adc_source(adc_sequences, i);
  if (adc_sequence.empty()) return adc_code;
  return adc_sequence[static_cast<std::size_t>(i) % adc_sequence.size()];
}

// One transfer on stream (controller * 8 + stream): memory side.
void Model::dma_write(unsigned id, std::uint16_t v) {
  const unsigned c = id / 8, s = id % 8;
  Stream& st = dma_[c][s];
  if ((st.cr & 1) == 0) return;
  const unsigned reg = s < 4 ? 0 : 1;
  const bool dbm = (st.cr >> 18) & 1;
  const bool m2p = ((st.cr >> 6) & 3) == 1;
  const std::uint32_t base = dbm && ((st.cr >> 19) & 1) ? st.m1ar : st.m0ar;
  const std::uint32_t size = 1u << ((st.cr >> 13) & 3);
  const std::uint32_t addr = base + (((st.cr >> 10) & 1) ? st.index * size : 0);
  void* p = host_pointer(addr);
  if (p == nullptr) {
    ++unmodelled_accesses;
  } else if (!m2p) {
    if (size == 2) *static_cast<volatile std::uint16_t*>(p) = v;
    else if (size == 1) *static_cast<volatile std::uint8_t*>(p) = static_cast<std::uint8_t>(v);
    else *static_cast<volatile std::uint32_t*>(p) = v;
  }
  ++st.index;
  --st.ndtr;
  if (st.ndtr == st.reload / 2) dma_isr_[c][reg] |= kHtif << flag_shift(s);
  if (st.ndtr == 0) {
    dma_isr_[c][reg] |= kTcif << flag_shift(s);
    st.index = 0;
    if (((st.cr >> 8) & 1) || dbm) st.ndtr = st.reload;
    else st.cr &= ~1u;
    if (dbm) st.cr ^= 1u << 19;
  }
}

void Model::erase_sector(unsigned s) {
  std::fill_n(flash_.begin() + sector_base(s) / 4, sector_size(s) / 4, 0xFFFFFFFFu);
}

// ---- interrupts ----

bool Model::line_level(unsigned irq) const {
  const auto dma_level = [&](unsigned c, unsigned s) {
    const std::uint32_t f = dma_isr_[c][s < 4 ? 0 : 1] >> flag_shift(s);
    const std::uint32_t cr = dma_[c][s].cr;
    return ((f & kTcif) && (cr & (1u << 4))) || ((f & kTeif) && (cr & (1u << 2))) ||
           ((f & kHtif) && (cr & (1u << 3)));
  };
  switch (irq) {
    case 16: return dma_level(0, 5);
    case 28: return (tim2_sr_ & 1) && (tim2_dier_ & 1);
    case 38: return ((us_sr_ & 0x28) && (us_cr1_ & (1u << 5))) || ((us_sr_ & 0x80) && (us_cr1_ & 0x80));
    case 56: return dma_level(1, 0);
    case 58: return dma_level(1, 2);
    case 59: return dma_level(1, 3);
    default: return false;
  }
}

void Model::take_interrupts() {
  while (!in_handler_) {
    unsigned take = 96;
    for (unsigned i = 0; i < 96; ++i) {
      if (line_level(i)) nvic_latch_[i] = true;  // level-sensitive: pends while asserted
      if (take == 96 && nvic_enabled_[i] && nvic_latch_[i]) take = i;
    }
    if (take == 96) return;
    in_handler_ = true;
    nvic_latch_[take] = false;
    if (fl_busy_until_ > now_) run_to(fl_busy_until_);  // the vector is fetched from flash
    auto d = entry_delay_units.find(take);
    if (d != entry_delay_units.end()) {
      run_to(now_ + d->second);
      entry_delay_units.erase(d);
    }
    ++entries_[take];
    auto h = handlers.find(take);
    if (h != handlers.end()) h->second();
    in_handler_ = false;
  }
}

void Model::access_point() {
  ++accesses;
  if (complete_after_accesses > 0 && --complete_after_accesses == 0) adc_complete_sequence();
  if (fl_busy_until_ > now_ && ram_depth_ == 0) run_to(fl_busy_until_);  // code fetch stalls
  run_to(now_ + kAccessCycles * core_units());
}

void Model::barrier() {
  access_point();
  if (!in_handler_) take_interrupts();
}

// ---- registers ----

std::uint32_t Model::read(std::uintptr_t a, unsigned bytes) {
  access_point();
  std::uint32_t v = 0;
  const auto in = [&](std::uintptr_t base, std::uintptr_t size) { return a >= base && a < base + size; };
  if (in(kFlashMem, 0x100000)) {
    if (fl_busy_until_ > now_) run_to(fl_busy_until_);  // a flash read waits for the operation
    v = flash_[(a - kFlashMem) / 4];
  } else if (in(kRcc, 0x400)) {
    switch (a - kRcc) {
      case 0x00: v = rcc_cr_; break;
      case 0x04: v = rcc_pllcfgr_; break;
      case 0x08: v = rcc_cfgr_; break;
      case 0x0C: v = rcc_cir_; break;
      case 0x74: v = rcc_csr_; break;
      default: v = regs_[a]; break;
    }
  } else if (in(kGpio[0], 0xC00)) {
    const unsigned p = static_cast<unsigned>((a - kGpio[0]) / 0x400);
    Port& g = gpio_[p];
    switch ((a - kGpio[0]) % 0x400) {
      case 0x00: v = g.moder; break;
      case 0x0C: v = g.pupdr; break;
      case 0x10:
        for (unsigned pin = 0; pin < 16; ++pin) {
          const std::uint32_t mode = (g.moder >> (2 * pin)) & 3, pull = (g.pupdr >> (2 * pin)) & 3;
          int level = mode == 1 ? static_cast<int>((g.odr >> pin) & 1) : pull == 1 ? 1 : 0;
          if (forced_[p][pin] >= 0) level = forced_[p][pin];
          v |= static_cast<std::uint32_t>(level) << pin;
        }
        break;
      case 0x14: v = g.odr; break;
      case 0x20: v = g.afrl; break;
      case 0x24: v = g.afrh; break;
      default: v = regs_[a]; break;
    }
  } else if (in(kTim2, 0x400)) {
    switch (a - kTim2) {
      case 0x00: v = tim2_cr1_; break;
      case 0x04: v = tim2_cr2_; break;
      case 0x0C: v = tim2_dier_; break;
      case 0x10: v = tim2_sr_; break;
      case 0x24:
        if (tim2_cr1_ & 1) {
          const std::uint64_t per_count = kUnitsPerSecond * (tim2_psc_active_ + 1ull) / tim2_clk_hz();
          v = tim2_cnt_ + static_cast<std::uint32_t>((now_ - tim2_next_count_) / per_count);
        } else {
          v = tim2_cnt_;
        }
        break;
      case 0x28: v = tim2_psc_; break;
      case 0x2C: v = tim2_arr_; break;
      default: v = regs_[a]; break;
    }
  } else if (in(kDac, 0x400)) {
    v = (a - kDac) == 0x00 ? dac_cr_ : (a - kDac) == 0x08 ? dac_dhr_ : (a - kDac) == 0x2C ? (force_dac_dor >= 0 ? static_cast<std::uint32_t>(force_dac_dor) : dac_dor_) : regs_[a];
  } else if (in(kIwdg, 0x400)) {
    if (a - kIwdg == 0x0C) v = (now_ < iwdg_pvu_until_ ? 1u : 0u) | (now_ < iwdg_rvu_until_ ? 2u : 0u);
    else if (a - kIwdg == 0x04) v = iwdg_pr_;
    else if (a - kIwdg == 0x08) v = iwdg_rlr_;
  } else if (in(kUsart2, 0x400)) {
    switch (a - kUsart2) {
      case 0x00:
        v = us_sr_ & ~0xC0u;
        if (now_ >= us_tx_busy_until_) v |= 0xC0;  // TXE | TC
        break;
      case 0x04: v = us_dr_; us_sr_ &= ~((1u << 5) | (1u << 3)); break;  // RXNE, ORE (after an SR read)
      case 0x08: v = us_brr_; break;
      case 0x0C: v = us_cr1_; break;
      case 0x14: v = us_cr3_; break;
      default: v = regs_[a]; break;
    }
  } else if (in(kSpi1, 0x400)) {
    switch (a - kSpi1) {
      case 0x00: v = spi_cr1_; break;
      case 0x04: v = spi_cr2_; break;
      case 0x08:
        v = spi_sr_ & ~(2u | 0x80u);
        if (spi_words_queued_ < 2) v |= 2;   // TXE
        if (spi_words_queued_ > 0) v |= 0x80; // BSY
        break;
      case 0x0C: v = spi_dr_rx_; spi_sr_ &= ~1u; break;
      default: v = regs_[a]; break;
    }
  } else if (in(kAdc1, 0x400)) {
    switch (a - kAdc1) {
      case 0x00: v = adc_sr_; break;
      case 0x04: v = adc_cr1_; break;
      case 0x08: v = adc_cr2_; break;
      case 0x10: v = adc_smpr2_; break;
      case 0x2C: v = adc_sqr1_; break;
      case 0x4C: v = adc_dr_; adc_sr_ &= ~2u; break;
      case 0x304: v = adc_ccr_; break;
      default: v = regs_[a]; break;
    }
  } else if (in(kDma[0], 0x400) || in(kDma[1], 0x400)) {
    const unsigned c = in(kDma[1], 0x400) ? 1 : 0;
    const std::uintptr_t off = a - kDma[c];
    if (off == 0x00 || off == 0x04) v = dma_isr_[c][off / 4];
    else if (off >= 0x10 && off < 0x10 + 8 * 0x18) {
      const Stream& st = dma_[c][(off - 0x10) / 0x18];
      switch ((off - 0x10) % 0x18) {
        case 0x00: v = st.cr; break;
        case 0x04: v = st.ndtr; break;
        case 0x08: v = st.par; break;
        case 0x0C: v = st.m0ar; break;
        case 0x10: v = st.m1ar; break;
        case 0x14: v = st.fcr; break;
      }
    }
  } else if (in(kFlash, 0x400)) {
    switch (a - kFlash) {
      case 0x00: v = fl_acr_; break;
      case 0x0C: v = fl_sr_ | (fl_busy_until_ > now_ ? 1u << 16 : 0u); break;
      case 0x10: v = fl_cr_; break;
      case 0x14: v = fl_optcr_; break;
      default: break;
    }
  } else if (in(kNvic, 0x200)) {
    const std::uintptr_t off = a - kNvic;
    const unsigned word = static_cast<unsigned>((off % 0x80) / 4);
    for (unsigned b = 0; b < 32 && word * 32 + b < 96; ++b) {
      const bool bit = off < 0x100 ? nvic_enabled_[word * 32 + b] : nvic_latch_[word * 32 + b];
      v |= static_cast<std::uint32_t>(bit) << b;
    }
  } else if (a == kDwt + 4) {
    v = (dwt_ctrl_ & 1) ? dwt_start_ + static_cast<std::uint32_t>((now_ - dwt_base_) / core_units()) : dwt_start_;
  } else if (a == kDwt) {
    v = dwt_ctrl_;
  } else if (a == kDemcr) {
    v = demcr_;
  } else if (in(kPwr, 0x400) || in(0xE000E400, 0x60) || in(0xE000ED00, 0x100)) {
    v = regs_[a];
  } else {
    ++unmodelled_accesses;
    std::fprintf(stderr, "model: read of unmodelled address 0x%08lx\n", static_cast<unsigned long>(a));
  }
  if (bytes == 1) v &= 0xFF;
  if (!in_handler_) take_interrupts();
  return v;
}

void Model::write(std::uintptr_t a, std::uint32_t v, unsigned bytes) {
  access_point();
  const auto in = [&](std::uintptr_t base, std::uintptr_t size) { return a >= base && a < base + size; };
  (void)bytes;
  if (in(kFlashMem, 0x100000)) {
    if (fl_busy_until_ > now_) run_to(fl_busy_until_);
    if ((fl_cr_ & 1) == 0 || (fl_cr_ & 0x80000000u)) {
      fl_sr_ |= 1u << 7;  // PGSERR: a write without PG
    } else if (((fl_cr_ >> 8) & 3) != 2) {
      fl_sr_ |= 1u << 6;  // PGPERR: access size does not match PSIZE
    } else {
      flash_[(a - kFlashMem) / 4] &= v;  // programming only clears bits
      fl_busy_until_ = now_ + static_cast<std::uint64_t>(flash_times.program_word_s * kUnitsPerSecond);
    }
  } else if (in(kRcc, 0x400)) {
    switch (a - kRcc) {
      case 0x00: {
        rcc_cr_ = v & ~0x02020002u;  // HSIRDY, HSERDY, PLLRDY are the hardware's
        if (v & 1) rcc_cr_ |= 2;
        if ((v & (1u << 16)) && !hse_fails) rcc_cr_ |= 1u << 17;
        if ((v & (1u << 24)) && (!(rcc_pllcfgr_ & (1u << 22)) || !hse_fails)) rcc_cr_ |= 1u << 25;
        break;
      }
      case 0x04: rcc_pllcfgr_ = v; break;
      case 0x08: {
        const std::uint32_t sw = v & 3;
        const bool ready = sw == 0 ? (rcc_cr_ & 2) : sw == 1 ? (rcc_cr_ & (1u << 17)) : (rcc_cr_ & (1u << 25));
        // Keep DWT counting in core cycles across a clock switch.
        const std::uint32_t cyc = (dwt_ctrl_ & 1) ? dwt_start_ + static_cast<std::uint32_t>((now_ - dwt_base_) / core_units()) : dwt_start_;
        rcc_cfgr_ = (v & ~0xCu) | ((ready ? sw : (rcc_cfgr_ >> 2) & 3) << 2);
        if (hclk_hz() > ((fl_acr_ & 0xF) + 1) * 30000000u) ++clock_errors;  // RM0090 table 10, 2.7-3.6 V
        dwt_start_ = cyc;
        dwt_base_ = now_;
        break;
      }
      case 0x0C: rcc_cir_ = (rcc_cir_ & ~((v >> 16) & 0xFF)) | (v & 0xFF00u); break;
      case 0x74:
        if (v & (1u << 24)) rcc_csr_ &= 0x00FFFFFFu;  // RMVF
        rcc_csr_ = (rcc_csr_ & 0xFF000000u) | (v & 1u) | ((v & 1u) << 1);
        break;
      default: regs_[a] = v; break;
    }
  } else if (in(kGpio[0], 0xC00)) {
    Port& g = gpio_[(a - kGpio[0]) / 0x400];
    switch ((a - kGpio[0]) % 0x400) {
      case 0x00: g.moder = v; break;
      case 0x0C: g.pupdr = v; break;
      case 0x14: g.odr = v & 0xFFFF; break;
      case 0x18: g.odr = ((g.odr & ~(v >> 16)) | v) & 0xFFFF; break;  // set wins over reset
      case 0x20: g.afrl = v; break;
      case 0x24: g.afrh = v; break;
      default: regs_[a] = v; break;
    }
  } else if (in(kTim2, 0x400)) {
    switch (a - kTim2) {
      case 0x00:
        if ((v & 1) && !(tim2_cr1_ & 1)) tim2_next_count_ = now_;
        tim2_cr1_ = v;
        break;
      case 0x04: tim2_cr2_ = v; break;
      case 0x0C: tim2_dier_ = v; break;
      case 0x10: tim2_sr_ &= v; break;  // rc_w0
      case 0x14:
        if (v & 1) { tim2_cnt_ = 0; tim2_psc_active_ = tim2_psc_; tim2_next_count_ = now_; tim2_sr_ |= 1; }
        break;
      case 0x24: tim2_cnt_ = v; tim2_next_count_ = now_; break;
      case 0x28: tim2_psc_ = v & 0xFFFF; break;
      case 0x2C: tim2_arr_ = v; break;
      default: regs_[a] = v; break;
    }
  } else if (in(kDac, 0x400)) {
    if (a - kDac == 0x00) dac_cr_ = v;
    else if (a - kDac == 0x08) { dac_dhr_ = v & 0xFFF; dac_dor_ = dac_dhr_; }  // no trigger: DOR one APB1 clock later
    else regs_[a] = v;
  } else if (in(kIwdg, 0x400)) {
    const std::uintptr_t off = a - kIwdg;
    if (off == 0x00) {
      const auto reload = [&] {
        if (iwdg_running_) {
          const double div = 4.0 * (1u << iwdg_pr_);
          const double left = (iwdg_count_ + 1.0) * div / lsi_hz * kUnitsPerSecond - static_cast<double>(now_ - iwdg_time_);
          watchdog_min_left_units = std::min(watchdog_min_left_units, static_cast<std::uint64_t>(std::max(0.0, left)));
        }
        iwdg_time_ = now_;
        iwdg_count_ = iwdg_rlr_;
        watchdog_last_reload_units = now_;
      };
      if ((v & 0xFFFF) == 0xCCCC) { if (!iwdg_running_) { iwdg_running_ = true; iwdg_count_ = iwdg_rlr_; iwdg_time_ = now_; } rcc_csr_ |= 3; }
      else if ((v & 0xFFFF) == 0xAAAA) { reload(); iwdg_unlocked_ = false; }
      else if ((v & 0xFFFF) == 0x5555) iwdg_unlocked_ = true;
      else iwdg_unlocked_ = false;
    } else if ((off == 0x04 || off == 0x08) && iwdg_unlocked_) {
      // RM0090 19.4.4: a write while its own update flag is set is lost.
      std::uint64_t& busy = off == 0x04 ? iwdg_pvu_until_ : iwdg_rvu_until_;
      if (now_ < busy) return;
      if (off == 0x04) iwdg_pr_ = v & 7;
      else iwdg_rlr_ = v & 0xFFF;
      busy = now_ + static_cast<std::uint64_t>(5.0 / lsi_hz * kUnitsPerSecond);
    }
  } else if (in(kUsart2, 0x400)) {
    switch (a - kUsart2) {
      case 0x00: us_sr_ &= v | ~0x60u; break;
      case 0x04: {
        const std::uint64_t byte_units = kUnitsPerSecond * 10 * us_brr_ / pclk1_hz();
        us_tx_busy_until_ = std::max(us_tx_busy_until_, now_) + byte_units;
        uart_tx.push_back(static_cast<std::uint8_t>(v));
        break;
      }
      case 0x08: us_brr_ = v & 0xFFFF; break;
      case 0x0C: us_cr1_ = v; break;
      case 0x14: us_cr3_ = v; break;
      default: regs_[a] = v; break;
    }
  } else if (in(kSpi1, 0x400)) {
    switch (a - kSpi1) {
      case 0x00: spi_cr1_ = v; break;
      case 0x04: spi_cr2_ = v; break;
      case 0x08: spi_sr_ &= ~(~v & 0x10u); break;
      case 0x0C:
        if ((spi_cr1_ & 64) && spi_words_queued_ < 2) {
          if (++spi_words_queued_ == 1) { spi_word_index_ = 0; spi_start_word(); }
        }
        break;
      default: regs_[a] = v; break;
    }
  } else if (in(kAdc1, 0x400)) {
    switch (a - kAdc1) {
      case 0x00: adc_sr_ &= v; break;  // rc_w0
      case 0x04: adc_cr1_ = v; break;
      case 0x08: adc_cr2_ = v; break;
      case 0x10: adc_smpr2_ = v; break;
      case 0x2C: adc_sqr1_ = v; break;
      case 0x304: adc_ccr_ = v; break;
      default: regs_[a] = v; break;
    }
  } else if (in(kDma[0], 0x400) || in(kDma[1], 0x400)) {
    const unsigned c = in(kDma[1], 0x400) ? 1 : 0;
    const std::uintptr_t off = a - kDma[c];
    if (off == 0x08 || off == 0x0C) dma_isr_[c][(off - 8) / 4] &= ~v;
    else if (off >= 0x10 && off < 0x10 + 8 * 0x18) {
      Stream& st = dma_[c][(off - 0x10) / 0x18];
      const bool enabled = st.cr & 1;
      switch ((off - 0x10) % 0x18) {
        case 0x00:
          if (!enabled && (v & 1)) { st.reload = st.ndtr; st.index = 0; }
          // EN set with a transfer-complete flag still set does not start (10.3.17)
          st.cr = enabled && (v & 1) ? (st.cr & ~0x3Fu) | (v & 0x3Fu) | (st.cr & (1u << 19)) : v;
          break;
        case 0x04: if (!enabled) st.ndtr = v & 0xFFFF; break;
        case 0x08: if (!enabled) st.par = v; break;
        case 0x0C: st.m0ar = v; break;
        case 0x10: st.m1ar = v; break;
        case 0x14: st.fcr = v; break;
      }
    }
  } else if (in(kFlash, 0x400)) {
    switch (a - kFlash) {
      case 0x00: fl_acr_ = v & ~(3u << 11); break;  // ICRST/DCRST are pulses
      case 0x04:
        if (fl_key_state_ == 0 && v == 0x45670123u) fl_key_state_ = 1;
        else if (fl_key_state_ == 1 && v == 0xCDEF89ABu) { fl_key_state_ = 0; fl_cr_ &= ~0x80000000u; }
        else { fl_key_state_ = 0; fl_sr_ |= 1u << 7; }
        break;
      case 0x08:
        if (fl_optkey_state_ == 0 && v == 0x08192A3Bu) fl_optkey_state_ = 1;
        else if (fl_optkey_state_ == 1 && v == 0x4C5D6E7Fu) { fl_optkey_state_ = 0; fl_optcr_ &= ~1u; }
        else fl_optkey_state_ = 0;
        break;
      case 0x0C: fl_sr_ &= ~(v & 0xF3u); break;  // w1c error flags
      case 0x10:
        if (fl_cr_ & 0x80000000u) break;  // locked: ignored
        if (fl_busy_until_ > now_) { fl_sr_ |= 1u << 7; break; }
        fl_cr_ = v;
        if ((v & (1u << 16)) && (v & 2)) {
          const unsigned s = (v >> 3) & 0xF;
          pending_erase_sector_ = static_cast<int>(s);
          const double t = s < 4 ? flash_times.erase_16k_s : s == 4 ? flash_times.erase_64k_s : flash_times.erase_128k_s;
          fl_busy_until_ = now_ + static_cast<std::uint64_t>(t * kUnitsPerSecond);
          fl_cr_ &= ~(1u << 16);
        }
        break;
      case 0x14:
        if (fl_optcr_ & 1) break;
        fl_optcr_ = (v & ~2u);
        if (v & 2) fl_busy_until_ = now_ + static_cast<std::uint64_t>(flash_times.erase_16k_s * kUnitsPerSecond);
        if (v & 1) fl_optcr_ |= 1;
        break;
      default: break;
    }
  } else if (in(kNvic, 0x200)) {
    const std::uintptr_t off = a - kNvic;
    const unsigned word = static_cast<unsigned>((off % 0x80) / 4);
    for (unsigned b = 0; b < 32 && word * 32 + b < 96; ++b) {
      if ((v & (1u << b)) == 0) continue;
      const unsigned i = word * 32 + b;
      if (off < 0x80) nvic_enabled_[i] = true;
      else if (off < 0x100) nvic_enabled_[i] = false;
      else if (off < 0x180) nvic_latch_[i] = true;
      else nvic_latch_[i] = false;
    }
  } else if (a == kDwt + 4) {
    dwt_start_ = v;
    dwt_base_ = now_;
  } else if (a == kDwt) {
    if ((v & 1) && !(dwt_ctrl_ & 1)) dwt_base_ = now_;
    dwt_ctrl_ = v;
  } else if (a == kDemcr) {
    demcr_ = v;
  } else if (in(kPwr, 0x400) || in(0xE000E400, 0x60) || in(0xE000ED00, 0x100)) {
    regs_[a] = v;
  } else {
    ++unmodelled_accesses;
    std::fprintf(stderr, "model: write of unmodelled address 0x%08lx\n", static_cast<unsigned long>(a));
  }
  if (!in_handler_) take_interrupts();
}

}  // namespace aquaservo::stm32model

// ---- the seam ----
namespace aquaservo::hal::mmio {
std::uint32_t model_read(std::uintptr_t a, unsigned bytes) { return stm32model::model().read(a, bytes); }
void model_write(std::uintptr_t a, std::uint32_t v, unsigned bytes) { stm32model::model().write(a, v, bytes); }
std::uint32_t model_address_of(const volatile void* p) { return stm32model::model().address_of(p); }
void model_barrier() { stm32model::model().barrier(); }
void model_ram_code(bool enter) { stm32model::model().ram_code(enter); }
}  // namespace aquaservo::hal::mmio
