#include "g4.h"
#include "regs.h"

/* PLL: input / M = 4 MHz (VCO input 2.66..8 MHz), × N = 85 → VCO 340 MHz
 * (96..344 MHz), / R = 2 → 170 MHz SYSCLK. */
#define PLL_IN_HZ 4000000u
#define PLL_N 85u

static void spin(volatile uint32_t n) {
  while (n-- != 0u) {
  }
}

/* Every wait of the start-up is bounded: about 25 ms at the 16 MHz reset
 * clock (a few cycles per test). A flag that never comes ends the start-up
 * with G4_CLOCK_FAILED instead of hanging (the watchdog runs already). */
#define WAIT_LIMIT 100000u
#define WAIT_UNTIL(cond)                                       \
  do {                                                         \
    uint32_t n_ = 0u;                                          \
    while (!(cond)) {                                          \
      if (++n_ > WAIT_LIMIT) return G4_CLOCK_FAILED;           \
    }                                                          \
  } while (0)

g4_clock_t g4_clock_init(void) {
  /* Range 1 boost mode (R1MODE = 0) before raising SYSCLK above 150 MHz. */
  RCC_APB1ENR1 |= RCC_APB1ENR1_PWREN;
  (void)RCC_APB1ENR1;
  PWR_CR1 = (PWR_CR1 & ~PWR_CR1_VOS_MASK) | PWR_CR1_VOS_RANGE1;
  WAIT_UNTIL((PWR_SR2 & PWR_SR2_VOSF) == 0u);
  PWR_CR5 &= ~PWR_CR5_R1MODE;

  /* 4 wait states at 170 MHz in boost mode; prefetch, I- and D-cache. */
  FLASH_ACR = (FLASH_ACR & ~FLASH_ACR_LATENCY_MASK) | 4u | FLASH_ACR_PRFTEN | FLASH_ACR_ICEN |
              FLASH_ACR_DCEN;
  WAIT_UNTIL((FLASH_ACR & FLASH_ACR_LATENCY_MASK) == 4u);

  bool hse = false;
  uint32_t src = RCC_PLLCFGR_PLLSRC_HSI;
  uint32_t in_hz = 16000000u;
  if (G4_HSE_HZ != 0u && G4_HSE_HZ % PLL_IN_HZ == 0u) {
    RCC_CR |= RCC_CR_HSEON;
    /* ~10 ms at 16 MHz HSI (a few cycles per iteration). */
    for (uint32_t i = 0; i < 40000u; ++i) {
      if (RCC_CR & RCC_CR_HSERDY) {
        hse = true;
        break;
      }
    }
    if (hse) {
      src = RCC_PLLCFGR_PLLSRC_HSE;
      in_hz = G4_HSE_HZ;
    } else {
      RCC_CR &= ~RCC_CR_HSEON;
    }
  }
  const uint32_t m = in_hz / PLL_IN_HZ;
  RCC_CR &= ~RCC_CR_PLLON;
  WAIT_UNTIL((RCC_CR & RCC_CR_PLLRDY) == 0u);
  RCC_PLLCFGR = src | ((m - 1u) << RCC_PLLCFGR_PLLM_SHIFT) | (PLL_N << RCC_PLLCFGR_PLLN_SHIFT) |
                (0u << RCC_PLLCFGR_PLLR_SHIFT) | RCC_PLLCFGR_PLLREN;
  RCC_CR |= RCC_CR_PLLON;
  WAIT_UNTIL((RCC_CR & RCC_CR_PLLRDY) != 0u); /* still on HSI16 if it fails */

  /* Switch through AHB /2 (RM0440: above 80 MHz the step must be made with
   * the AHB prescaler at 2 for at least 1 µs), APB1 = APB2 = /1. */
  RCC_CFGR = (RCC_CFGR & ~(RCC_CFGR_HPRE_MASK | RCC_CFGR_PPRE1_MASK | RCC_CFGR_PPRE2_MASK)) |
             RCC_CFGR_HPRE_DIV2;
  RCC_CFGR = (RCC_CFGR & ~RCC_CFGR_SW_MASK) | RCC_CFGR_SW_PLL;
  WAIT_UNTIL((RCC_CFGR & RCC_CFGR_SWS_MASK) == RCC_CFGR_SWS_PLL);
  spin(200u); /* > 1 µs at 85 MHz */
  RCC_CFGR &= ~RCC_CFGR_HPRE_MASK;
  return hse ? G4_CLOCK_HSE : G4_CLOCK_HSI;
}
