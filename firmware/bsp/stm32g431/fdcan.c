#include "g4.h"
#include "regs.h"

#define RAM(off) D6_REG(SRAMCAN_BASE + (off))
#define INIT_TIMEOUT 1000000u

/* Element header bits (RM0440 message RAM): word 0 ESI[31] XTD[30] RTR[29]
 * ID[28:0] (standard id in [28:18]); word 1 FDF[21] BRS[20] DLC[19:16]. */
#define E_STDID_SHIFT 18u
#define E_FDF (1u << 21)
#define E_BRS (1u << 20)
#define E_DLC_SHIFT 16u
#define E_XTD (1u << 30)
#define E_RTR (1u << 29)
/* Standard filter element: SFT[31:30] = 01 dual id, SFEC[29:27] = 001 store
 * in Rx FIFO 0, SFID1[26:16], SFID2[10:0]. */
#define SF_DUAL (1u << 30)
#define SF_FIFO0 (1u << 27)

static void gpio_af9(unsigned pin) {
  GPIO_MODER(GPIOA_BASE) =
      (GPIO_MODER(GPIOA_BASE) & ~(3u << (2u * pin))) | (GPIO_MODE_AF << (2u * pin));
  const unsigned p = pin - 8u;
  GPIO_AFRH(GPIOA_BASE) = (GPIO_AFRH(GPIOA_BASE) & ~(0xFu << (4u * p))) | (9u << (4u * p));
}

static bool wait_init(bool set) {
  for (uint32_t i = 0; i < INIT_TIMEOUT; ++i) {
    if (((FDCAN_CCCR & FDCAN_CCCR_INIT) != 0u) == set) return true;
  }
  return false;
}

bool g4_fdcan_init(const g4_fdcan_config_t *cfg) {
  g4_bit_timing_t nt, dt;
  if (!g4_fdcan_timing(G4_SYSCLK_HZ, cfg->nominal_bps, 800u, false, &nt)) return false;
  if (cfg->fd && !g4_fdcan_timing(G4_SYSCLK_HZ, cfg->data_bps, 750u, true, &dt)) return false;
  bool tdc = false;
  uint32_t tdcr = 0u;
  if (cfg->fd && !g4_fdcan_tdc(&dt, cfg->data_bps, &tdc, &tdcr)) return false; /* TDCO > 127 */

  RCC_AHB2ENR |= RCC_AHB2ENR_GPIOAEN;
  RCC_CCIPR = (RCC_CCIPR & ~RCC_CCIPR_FDCANSEL_MASK) | RCC_CCIPR_FDCANSEL_PCLK1;
  RCC_APB1ENR1 |= RCC_APB1ENR1_FDCANEN;
  (void)RCC_APB1ENR1;
  gpio_af9(11u);
  gpio_af9(12u);

  FDCAN_CCCR |= FDCAN_CCCR_INIT;
  if (!wait_init(true)) return false;
  FDCAN_CCCR |= FDCAN_CCCR_CCE;

  /* Clear the whole FDCAN1 message RAM (undefined after power-up). */
  for (uint32_t off = 0; off < SRAMCAN_BYTES; off += 4u) RAM(off) = 0;

  uint32_t cccr = FDCAN_CCCR & ~(FDCAN_CCCR_FDOE | FDCAN_CCCR_BRSE | FDCAN_CCCR_TEST |
                                 FDCAN_CCCR_MON | FDCAN_CCCR_DAR);
  if (cfg->fd) cccr |= FDCAN_CCCR_FDOE | FDCAN_CCCR_BRSE;
  /* Internal loopback (RM0440 "loop back mode"): TEST + MON + TEST.LBCK, so
   * the self-test neither drives the bus nor needs an acknowledging node. */
  if (cfg->loopback) cccr |= FDCAN_CCCR_TEST | FDCAN_CCCR_MON;
  FDCAN_CCCR = cccr;
  if (cfg->loopback) FDCAN_TEST |= FDCAN_TEST_LBCK;

  FDCAN_NBTP = g4_fdcan_nbtp(&nt);
  if (cfg->fd) {
    /* Transmitter delay compensation where the data rate needs it, its
     * offset at the sample point (g4_fdcan_tdc: TDCO = DBRP·(1 + DTSEG1)
     * clocks, checked to fit). */
    FDCAN_TDCR = tdcr;
    FDCAN_DBTP = g4_fdcan_dbtp(&dt) | (tdc ? FDCAN_DBTP_TDC : 0u);
  }

  /* One standard filter: our COMMAND id → Rx FIFO 0; everything else,
   * remote frames and extended ids rejected. */
  RAM(SRAMCAN_FLS_OFF) =
      SF_DUAL | SF_FIFO0 | ((uint32_t)(cfg->accept_id & 0x7FFu) << 16) | (cfg->accept_id & 0x7FFu);
  FDCAN_RXGFC = (1u << FDCAN_RXGFC_LSS_SHIFT) | FDCAN_RXGFC_ANFS_REJECT | FDCAN_RXGFC_ANFE_REJECT |
                FDCAN_RXGFC_RRFS | FDCAN_RXGFC_RRFE;
  FDCAN_TXBC &= ~FDCAN_TXBC_TFQM; /* Tx FIFO: frames leave in queueing order */
  FDCAN_IR = 0xFFFFFFFFu;

  FDCAN_CCCR &= ~FDCAN_CCCR_INIT;
  return wait_init(false);
}

bool g4_fdcan_send(uint32_t id, const uint8_t *data, uint8_t len, bool fd, bool brs) {
  const uint8_t dlc = g4_fdcan_len_to_dlc(len);
  if (dlc == 0xFFu || (!fd && len > 8u) || id > 0x7FFu) return false;
  const uint32_t fqs = FDCAN_TXFQS;
  if (fqs & FDCAN_TXFQS_TFQF) return false;
  const uint32_t put = (fqs >> FDCAN_TXFQS_TFQPI_SHIFT) & 3u;
  const uint32_t base = SRAMCAN_TFQ_OFF + put * SRAMCAN_ELEM_BYTES;
  RAM(base) = id << E_STDID_SHIFT;
  RAM(base + 4u) = ((uint32_t)dlc << E_DLC_SHIFT) | (fd ? E_FDF : 0u) | (fd && brs ? E_BRS : 0u);
  for (uint32_t w = 0; w < ((uint32_t)len + 3u) / 4u; ++w) {
    uint32_t v = 0;
    for (uint32_t k = 0; k < 4u; ++k) {
      const uint32_t i = 4u * w + k;
      if (i < len) v |= (uint32_t)data[i] << (8u * k);
    }
    RAM(base + 8u + 4u * w) = v;
  }
  FDCAN_TXBAR = 1u << put;
  return true;
}

bool g4_fdcan_tx_free(void) {
  return (FDCAN_TXFQS & FDCAN_TXFQS_TFQF) == 0u;
}

bool g4_fdcan_recv(uint32_t *id, uint8_t *data, uint8_t *len, bool *fd, bool *brs) {
  const uint32_t s = FDCAN_RXF0S;
  if ((s & FDCAN_RXF0S_F0FL_MASK) == 0u) return false;
  const uint32_t get = (s >> FDCAN_RXF0S_F0GI_SHIFT) & 3u;
  const uint32_t base = SRAMCAN_RF0_OFF + get * SRAMCAN_ELEM_BYTES;
  const uint32_t r0 = RAM(base);
  const uint32_t r1 = RAM(base + 4u);
  *id = (r0 >> E_STDID_SHIFT) & 0x7FFu;
  *fd = (r1 & E_FDF) != 0u;
  *brs = (r1 & E_BRS) != 0u;
  uint8_t n = g4_fdcan_dlc_to_len((uint8_t)((r1 >> E_DLC_SHIFT) & 0xFu));
  if (!*fd && n > 8u) n = 8u; /* classic DLC 9..15 means 8 bytes */
  *len = n;
  for (uint32_t w = 0; w < ((uint32_t)n + 3u) / 4u; ++w) {
    const uint32_t v = RAM(base + 8u + 4u * w);
    for (uint32_t k = 0; k < 4u; ++k) {
      const uint32_t i = 4u * w + k;
      if (i < n) data[i] = (uint8_t)(v >> (8u * k));
    }
  }
  FDCAN_RXF0A = get;
  if (r0 & (E_XTD | E_RTR)) return false; /* filtered out anyway; never hand them up */
  return true;
}

bool g4_fdcan_error(void) {
  /* PSR: EP[5] error passive, BO[7] bus off. Bus off sets CCCR.INIT; clearing
   * it starts the recovery (128 × 11 recessive bits), the configuration kept. */
  const uint32_t psr = FDCAN_PSR;
  if ((psr & FDCAN_PSR_BO) && (FDCAN_CCCR & FDCAN_CCCR_INIT)) FDCAN_CCCR &= ~FDCAN_CCCR_INIT;
  return (psr & ((1u << 5) | FDCAN_PSR_BO)) != 0u;
}
