// The STM32F407 register model's register file: what each read and write
// of a modelled register does (RM0090 rev 19, section per peripheral).
// Time, events and interrupts are in stm32f4_model.cc.
#include <algorithm>
#include <cstdio>

#include "stm32f4_model.h"
#include "stm32f4_model_map.h"

namespace aquaservo::stm32model {

using namespace detail;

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
          // PC0/PC1: the end switches' closed contacts pull an input to 0.
          if (p == 2 && pin < 2 && mode != 1 && !(pin == 0 ? end_switch_low_open : end_switch_high_open))
            level = 0;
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
  } else if (in(kAdc2, 0x100) && adc2_read(a - kAdc2, v)) {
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
  } else if (in(kAdc2, 0x100) && adc2_write(a - kAdc2, v)) {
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
