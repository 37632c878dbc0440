// The STM32F407 register model (stm32f4_model.h). Register layouts and
// reset values from RM0090 rev 19; sections named where a rule is used.
#include "stm32f4_model.h"

#include <algorithm>
#include <cstdio>
#include <memory>

#include "aquaservo/hal/stm32f4_mmio.h"
#include "stm32f4_model_map.h"

namespace aquaservo::stm32model {

using namespace detail;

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
  dac_offset_v = keep.dac_offset_v;
  dac_gain_error = keep.dac_gain_error;
  adc_error_lsb = keep.adc_error_lsb;
  end_switch_low_open = keep.end_switch_low_open;
  end_switch_high_open = keep.end_switch_high_open;
  pa4_stuck_v = keep.pa4_stuck_v;
  dac_output_open = keep.dac_output_open;
  pa4_bias_v = keep.pa4_bias_v;
  nmi_handler = keep.nmi_handler;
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
    spi_feed();
    std::uint64_t next = t;
    // TIM2 update
    std::uint64_t tim_next = ~0ull;
    if (tim2_cr1_ & 1) {
      const std::uint64_t per_count = kUnitsPerSecond * (tim2_psc_active_ + 1ull) / tim2_clk_hz();
      tim_next = tim2_next_count_ + per_count * (static_cast<std::uint64_t>(tim2_arr_) + 1 - tim2_cnt_);
      next = std::min(next, tim_next);
    }
    next = std::min({next, adc_next_done_, adc2_next_done_, spi_next_done_, us_next_rx_});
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
      if (((tim2_cr2_ >> 4) & 7) == 2) {
        adc_trigger();
        if (((adc2_cr2_ >> 28) & 3) == 1 && ((adc2_cr2_ >> 24) & 0xF) == 6) adc2_start();
      }
    }
    if (adc2_next_done_ <= now_) adc2_finish();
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
  spi_feed();
}

// SPI with TX DMA: keep the transmit side fed (at every event, so a frame
// armed while time runs in one long step is clocked out, as on the chip).
void Model::spi_feed() {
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
  while (!in_handler_ && !in_reset) {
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

}  // namespace aquaservo::stm32model

// ---- the seam ----
namespace aquaservo::hal::mmio {
std::uint32_t model_read(std::uintptr_t a, unsigned bytes) { return stm32model::model().read(a, bytes); }
void model_write(std::uintptr_t a, std::uint32_t v, unsigned bytes) { stm32model::model().write(a, v, bytes); }
std::uint32_t model_address_of(const volatile void* p) { return stm32model::model().address_of(p); }
void model_barrier() { stm32model::model().barrier(); }
void model_ram_code(bool enter) { stm32model::model().ram_code(enter); }
void model_wait_for_reset() { stm32model::model().wait_for_reset(); }
}  // namespace aquaservo::hal::mmio
