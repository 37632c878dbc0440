// USART2 link of the STM32F4 backend (stm32f4_serial.cc): set-up here,
// serial_read()/serial_write() as Stm32f4Backend members.
#pragma once

namespace aquaservo::hal::stm32f4 {

/// PA2/PA3 as USART2 (AF7, PA3 pulled up), BRR for 115200 Bd at PCLK1, the
/// receive DMA (DMA1 stream 5, circular into the ring), then UE/TE/RE.
/// Main context, once, with the USART2 and DMA1 clocks on.
void serial_init();

}  // namespace aquaservo::hal::stm32f4
