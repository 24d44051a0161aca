/* Bare-metal start of the FIL harness on QEMU (mps2-an386 Cortex-M4F,
 * microbit Cortex-M0+): vector table, .data/.bss set-up, FPU on for
 * hard-float builds, fil_main(), exit through ARM semihosting. */
#include <stdint.h>

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int fil_main(void);
void fil_write(const char *s);
void Reset_Handler(void);
void Fault_Handler(void);

/* Semihosting call (BKPT 0xAB): r0 operation, r1 argument. */
static uint32_t semihost(uint32_t op, const void *arg) {
  register uint32_t r0 __asm__("r0") = op;
  register const void *r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

#define SYS_WRITE0 0x04u
#define SYS_EXIT 0x18u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u
#define ADP_STOPPED_RUNTIME_ERROR 0x20023u

void fil_write(const char *s) {
  (void)semihost(SYS_WRITE0, s);
}

static void fil_exit(int code) {
  /* AArch32 SYS_EXIT takes the reason itself: ApplicationExit → QEMU exit 0,
   * anything else → exit 1. */
  (void)semihost(SYS_EXIT, (const void *)(uintptr_t)(code == 0 ? ADP_STOPPED_APPLICATION_EXIT
                                                               : ADP_STOPPED_RUNTIME_ERROR));
  for (;;) {
  }
}

void Fault_Handler(void) {
  fil_write("fil: fault\n");
  fil_exit(1);
}

void Reset_Handler(void) {
  uint32_t *src = &_sidata;
  for (uint32_t *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (uint32_t *dst = &_sbss; dst < &_ebss;) *dst++ = 0;
#if defined(__ARM_FP)
  *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20; /* CPACR: CP10, CP11 full access */
  __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif
  fil_exit(fil_main());
}

typedef void (*vector_t)(void);
__attribute__((section(".isr_vector"), used)) static const vector_t fil_vectors[16] = {
    (vector_t)(uintptr_t)&_estack,
    Reset_Handler,
    Fault_Handler,
    Fault_Handler,
    Fault_Handler,
    Fault_Handler,
    Fault_Handler,
    0,
    0,
    0,
    0,
    Fault_Handler,
    Fault_Handler,
    0,
    Fault_Handler,
    Fault_Handler};
