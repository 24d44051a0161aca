/// @file startup.c
/// Minimal Cortex-M startup for the FIL images (M4 and M0+): vector table,
/// Reset_Handler that copies .data, zeroes .bss, enables the FPU when built
/// hard-float, runs fil_run() and exits QEMU through semihosting with its
/// result. Symbols come from the linker scripts (mps2-an386.ld, microbit.ld).
#include <stdint.h>

#include "fil_io.h"

extern uint32_t __data_load__, __data_start__, __data_end__, __bss_start__, __bss_end__;
extern uint32_t __stack_top__;
void fil_exit(int code);
void Reset_Handler(void);
void Default_Handler(void);

void Default_Handler(void) {
  fil_puts("d6fix-fil: fault\n");
  fil_exit(1);
}

void Reset_Handler(void) {
  uint32_t *src = &__data_load__, *dst = &__data_start__;
  while (dst < &__data_end__)
    *dst++ = *src++;
  for (dst = &__bss_start__; dst < &__bss_end__;)
    *dst++ = 0;
#if defined(__ARM_FP)
  /* CPACR: full access to CP10 and CP11 */
  *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
  __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif
  fil_exit(fil_run());
}

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)&__stack_top__, /* initial SP */
    Reset_Handler,   Default_Handler, /* NMI */
    Default_Handler,                  /* HardFault */
    Default_Handler, Default_Handler, Default_Handler, 0, 0, 0, 0,
    Default_Handler, /* SVC */
    Default_Handler, 0,
    Default_Handler, /* PendSV */
    Default_Handler  /* SysTick */
};
