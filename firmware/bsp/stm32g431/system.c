#include "g4.h"
#include "regs.h"

void g4_tim2_init(void) {
  RCC_APB1ENR1 |= RCC_APB1ENR1_TIM2EN;
  (void)RCC_APB1ENR1;
  TIM2_CR1 = 0;
  TIM2_PSC = G4_SYSCLK_HZ / 1000000u - 1u; /* 1 MHz */
  TIM2_ARR = 0xFFFFFFFFu;
  TIM2_EGR = TIM_EGR_UG; /* load PSC */
  TIM2_SR = 0;
  TIM2_CR1 = TIM_CR1_CEN;
}

void g4_delay_us(uint32_t us) {
  const uint32_t t0 = TIM2_CNT;
  while ((uint32_t)(TIM2_CNT - t0) < us) {
  }
}

void g4_iwdg_start(uint32_t timeout_ms) {
  /* LSI 32 kHz / 32 (PR = 3) = 1 kHz: RLR = timeout in ms (≤ 4095). */
  if (timeout_ms > 4000u) timeout_ms = 4000u;
  if (timeout_ms < 2u) timeout_ms = 2u;
  /* A debugger halting the core freezes the watchdog too (else every
   * breakpoint longer than the timeout resets the board). */
  DBGMCU_APB1FZR1 |= DBGMCU_APB1FZR1_DBG_IWDG_STOP;
  IWDG_KR = IWDG_KEY_START;
  IWDG_KR = IWDG_KEY_UNLOCK;
  IWDG_PR = 3u;
  IWDG_RLR = timeout_ms - 1u;
  for (uint32_t i = 0; i < 1000000u && IWDG_SR != 0u; ++i) {
  }
  IWDG_KR = IWDG_KEY_RELOAD;
}

void g4_iwdg_kick(void) {
  IWDG_KR = IWDG_KEY_RELOAD;
}

bool g4_reset_was_iwdg(void) {
  const bool wd = (RCC_CSR & RCC_CSR_IWDGRSTF) != 0u;
  RCC_CSR |= RCC_CSR_RMVF;
  return wd;
}

void g4_system_reset(void) {
  __asm volatile("dsb 0xF" ::: "memory");
  SCB_AIRCR = SCB_AIRCR_VECTKEY | SCB_AIRCR_SYSRESETREQ;
  __asm volatile("dsb 0xF" ::: "memory");
  for (;;) {
  }
}
