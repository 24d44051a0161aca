#ifndef D6_G4_H
#define D6_G4_H
/// @file g4.h
/// STM32G431 board support drivers (module prefix g4_): clock tree, SPI for
/// the six encoders, FDCAN1, flash configuration page, TIM2 time base and
/// sampling tick, independent watchdog. Register facts from RM0440 (regs.h).
/// Polled drivers, no interrupts: the sampling loop is the only thread.
///
/// Pin map of the Delta6 sensor board (README.md):
///   SPI1  PA5 SCK, PA6 MISO, PA7 MOSI (AF5); each encoder's single data line
///         is tied to MISO and, through a series resistor, to MOSI (3-wire
///         SPI on a full-duplex port; the reply overrides the idle-high MOSI)
///   CS    PB0, PB1, PB2, PB3, PB4, PB5 for encoders 1..6 (active low)
///   FDCAN1 PA11 RX, PA12 TX (AF9)

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "fdcan_timing.h"

/// System clock after g4_clock_init: 170 MHz (AHB = APB1 = APB2 = SYSCLK).
#define G4_SYSCLK_HZ 170000000u
/// HSE crystal frequency on the board, Hz (0: none, run from HSI16).
#ifndef G4_HSE_HZ
#define G4_HSE_HZ 8000000u
#endif
/// SPI1 prescaler exponent: f_SCK = 170 MHz / 2^(BR+1). 7 → 664 kHz.
#ifndef G4_SPI_BR
#define G4_SPI_BR 7u
#endif
/// Highest sampling rate, Hz: six encoder transfers (~0.5 ms at G4_SPI_BR 7)
/// must fit in one period together with the update and the CAN frames.
#ifndef G4_MAX_RATE_HZ
#define G4_MAX_RATE_HZ 2000u
#endif
/// Idle time between bytes of an encoder transaction and between encoders, µs.
#ifndef G4_SPI_GAP_US
#define G4_SPI_GAP_US 2u
#endif

/// Clock tree to 170 MHz: range 1 boost mode, 4 flash wait states, prefetch
/// and caches, PLL from HSE (G4_HSE_HZ) or HSI16 (if the HSE does not start
/// within ~10 ms) to VCO 340 MHz, R /2; the AHB /2 step while switching.
/// Every wait is bounded (~25 ms at the reset clock); a flag that never comes
/// (PLL that does not lock, switch that does not happen) returns
/// G4_CLOCK_FAILED, the core still on a 16 MHz clock.
typedef enum {
  G4_CLOCK_HSE = 0,    ///< 170 MHz from the crystal
  G4_CLOCK_HSI = 1,    ///< 170 MHz from HSI16 (the crystal did not start)
  G4_CLOCK_FAILED = 2  ///< no 170 MHz: the start-up must not go on
} g4_clock_t;
g4_clock_t g4_clock_init(void);

/// TIM2 as a free-running 1 MHz 32-bit counter (time base and sampling tick).
void g4_tim2_init(void);
static inline uint32_t g4_tim2_us(void);

/// Busy-waits us microseconds on TIM2.
void g4_delay_us(uint32_t us);

/// SPI1 master, 8-bit, MSB first, mode 1 (CPOL 0, CPHA 1), software NSS;
/// the six chip selects as push-pull outputs, high.
void g4_spi_init(void);
/// One encoder transaction: CS low, n bytes out/in, CS high. false on timeout.
bool g4_spi_xfer(unsigned cs, const uint8_t *tx, uint8_t *rx, size_t n);

/// FDCAN1 configuration.
typedef struct {
  uint32_t nominal_bps;  ///< arbitration bit rate, e.g. 1 000 000
  uint32_t data_bps;     ///< data-phase bit rate (FD with BRS), e.g. 5 000 000
  bool fd;               ///< enable CAN FD frames with bit-rate switching
  bool loopback;         ///< internal loopback (self test, no bus needed)
  uint16_t accept_id;    ///< the one standard id accepted into Rx FIFO 0
} g4_fdcan_config_t;
/// Initialises FDCAN1 (kernel clock PCLK1 = 170 MHz): bit timing from
/// fdcan_timing.h, filter: accept_id only → Rx FIFO 0, reject everything
/// else, Tx FIFO mode. false when the bit rates cannot be made.
bool g4_fdcan_init(const g4_fdcan_config_t *cfg);
/// Queues one frame (standard id). len: 0..8, or FD 12..64 in DLC steps.
/// false when the Tx FIFO is full or the length is not a DLC length.
bool g4_fdcan_send(uint32_t id, const uint8_t *data, uint8_t len, bool fd, bool brs);
/// true when the Tx FIFO has a free element (3 in the fixed message RAM).
bool g4_fdcan_tx_free(void);
/// Takes one frame from Rx FIFO 0. false when empty.
bool g4_fdcan_recv(uint32_t *id, uint8_t *data, uint8_t *len, bool *fd, bool *brs);
/// true when the controller is error passive or bus off; starts the bus-off
/// recovery.
bool g4_fdcan_error(void);

/// Flash page g4 reserves for the configuration (the last 2 KB page).
#define G4_CFG_PAGE (FLASH_PAGES - 1u)
/// Erases the configuration page and programs n bytes (n multiple of 8) as
/// double words, then verifies. false on any flash error.
bool g4_flash_cfg_write(const uint8_t *data, size_t n);
/// Copies n bytes from the configuration page.
void g4_flash_cfg_read(uint8_t *data, size_t n);

/// Independent watchdog from LSI (32 kHz): timeout ~timeout_ms (≤ 4000).
void g4_iwdg_start(uint32_t timeout_ms);
void g4_iwdg_kick(void);
/// Reset cause, read once after reset: true if the IWDG caused it. Clears the flags.
bool g4_reset_was_iwdg(void);
/// Software reset (SCB AIRCR SYSRESETREQ).
void g4_system_reset(void) __attribute__((noreturn));

#include "regs.h"
static inline uint32_t g4_tim2_us(void) {
  return TIM2_CNT;
}

#endif /* D6_G4_H */
