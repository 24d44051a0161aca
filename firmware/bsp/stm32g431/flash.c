#include "g4.h"
#include "regs.h"

#define CFG_ADDR (FLASH_BASE_ADDR + G4_CFG_PAGE * FLASH_PAGE_BYTES)
#define FLASH_TIMEOUT 20000000u /* page erase ≤ 40 ms at 170 MHz */
#define FLASH_ACR_ICRST (1u << 11)
#define FLASH_ACR_DCRST (1u << 12)

static bool wait_idle(void) {
  for (uint32_t i = 0; i < FLASH_TIMEOUT; ++i)
    if ((FLASH_SR & FLASH_SR_BSY) == 0u) return (FLASH_SR & FLASH_SR_ERRORS) == 0u;
  return false;
}

static void lock(void) {
  FLASH_CR |= FLASH_CR_LOCK;
}

static bool unlock(void) {
  if (FLASH_CR & FLASH_CR_LOCK) {
    FLASH_KEYR = FLASH_KEY1;
    FLASH_KEYR = FLASH_KEY2;
  }
  return (FLASH_CR & FLASH_CR_LOCK) == 0u;
}

/* After an erase the data cache may hold old lines: flush it (RM0440: reset
 * only while disabled). */
static void flush_dcache(void) {
  const uint32_t acr = FLASH_ACR;
  FLASH_ACR = acr & ~FLASH_ACR_DCEN;
  FLASH_ACR = (acr & ~FLASH_ACR_DCEN) | FLASH_ACR_DCRST;
  FLASH_ACR = acr & ~FLASH_ACR_DCRST;
}

bool g4_flash_cfg_write(const uint8_t *data, size_t n) {
  if ((n % 8u) != 0u || n > FLASH_PAGE_BYTES) return false;
  if (!wait_idle() && (FLASH_SR & FLASH_SR_BSY)) return false;
  FLASH_SR = FLASH_SR_ERRORS | FLASH_SR_EOP; /* write 1 to clear */
  if (!unlock()) return false;
  bool ok = true;
  /* Page erase. */
  FLASH_CR = (FLASH_CR & ~(FLASH_CR_PNB_MASK | FLASH_CR_PG)) | FLASH_CR_PER |
             (G4_CFG_PAGE << FLASH_CR_PNB_SHIFT);
  FLASH_CR |= FLASH_CR_STRT;
  ok = wait_idle();
  FLASH_CR &= ~(FLASH_CR_PER | FLASH_CR_PNB_MASK);
  /* Double-word programming: two 32-bit writes, low word first. */
  if (ok) {
    FLASH_CR |= FLASH_CR_PG;
    for (size_t i = 0; i < n && ok; i += 8u) {
      uint32_t lo = 0, hi = 0;
      for (unsigned k = 0; k < 4u; ++k) {
        lo |= (uint32_t)data[i + k] << (8u * k);
        hi |= (uint32_t)data[i + 4u + k] << (8u * k);
      }
      D6_REG(CFG_ADDR + i) = lo;
      D6_REG(CFG_ADDR + i + 4u) = hi;
      ok = wait_idle();
      if (FLASH_SR & FLASH_SR_EOP) FLASH_SR = FLASH_SR_EOP;
    }
    FLASH_CR &= ~FLASH_CR_PG;
  }
  lock();
  flush_dcache();
  if (!ok) return false;
  const volatile uint8_t *p = (const volatile uint8_t *)(uintptr_t)CFG_ADDR;
  for (size_t i = 0; i < n; ++i)
    if (p[i] != data[i]) return false;
  return true;
}

void g4_flash_cfg_read(uint8_t *data, size_t n) {
  const volatile uint8_t *p = (const volatile uint8_t *)(uintptr_t)CFG_ADDR;
  for (size_t i = 0; i < n && i < FLASH_PAGE_BYTES; ++i) data[i] = p[i];
}
