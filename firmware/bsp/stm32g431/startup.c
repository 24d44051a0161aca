/* Reset handler and vector table of the STM32G431 (Cortex-M4F). */
#include <stdint.h>

#include "regs.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);
void Reset_Handler(void);
void Default_Handler(void);

void Reset_Handler(void) {
  uint32_t *src = &_sidata;
  for (uint32_t *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (uint32_t *dst = &_sbss; dst < &_ebss;) *dst++ = 0;
#if defined(__ARM_FP)
  SCB_CPACR |= SCB_CPACR_CP10_CP11_FULL; /* the FPU, for hard-float builds */
  __asm volatile("dsb 0xF\n isb 0xF" ::: "memory");
#endif
  (void)main();
  for (;;) {
  }
}

/* Every fault and interrupt: stop here; the watchdog resets the MCU. */
void Default_Handler(void) {
  for (;;) {
  }
}

/* 16 core exceptions + 102 interrupt lines of the STM32G4 (RM0440 table 97). */
#define G4_IRQ_LINES 102
typedef void (*vector_t)(void);
__attribute__((section(".isr_vector"), used)) const vector_t g4_vectors[16 + G4_IRQ_LINES] = {
    [0] = (vector_t)(uintptr_t)&_estack,
    [1] = Reset_Handler,
    [2 ... 15] = Default_Handler,
    [16 ... 16 + G4_IRQ_LINES - 1] = Default_Handler,
};
