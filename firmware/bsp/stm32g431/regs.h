#ifndef D6_STM32G431_REGS_H
#define D6_STM32G431_REGS_H
/// @file regs.h
/// The STM32G431 registers this board support uses, written from the facts of
/// the reference manual RM0440 (memory map, register offsets, bit positions)
/// and the Cortex-M4 architecture manual (SCB, CPACR). Only what is used.

#include <stdint.h>

#define D6_REG(addr) (*(volatile uint32_t *)(uintptr_t)(addr))

/* ---- Cortex-M4 system control ---------------------------------------- */
#define SCB_AIRCR D6_REG(0xE000ED0Cu)
#define SCB_AIRCR_VECTKEY (0x05FAu << 16)
#define SCB_AIRCR_SYSRESETREQ (1u << 2)
#define SCB_CPACR D6_REG(0xE000ED88u)
#define SCB_CPACR_CP10_CP11_FULL (0xFu << 20)

/* ---- Memory map -------------------------------------------------------- */
#define FLASH_BASE_ADDR 0x08000000u
#define FLASH_PAGE_BYTES 2048u /* single bank, category 2: 64 pages of 2 KB */
#define FLASH_PAGES 64u

/* ---- RCC (0x4002 1000) -------------------------------------------------- */
#define RCC_BASE 0x40021000u
#define RCC_CR D6_REG(RCC_BASE + 0x00u)
#define RCC_CR_HSION (1u << 8)
#define RCC_CR_HSIRDY (1u << 10)
#define RCC_CR_HSEON (1u << 16)
#define RCC_CR_HSERDY (1u << 17)
#define RCC_CR_PLLON (1u << 24)
#define RCC_CR_PLLRDY (1u << 25)
#define RCC_CFGR D6_REG(RCC_BASE + 0x08u)
#define RCC_CFGR_SW_MASK (3u << 0)
#define RCC_CFGR_SW_PLL (3u << 0)
#define RCC_CFGR_SWS_MASK (3u << 2)
#define RCC_CFGR_SWS_PLL (3u << 2)
#define RCC_CFGR_HPRE_MASK (0xFu << 4)
#define RCC_CFGR_HPRE_DIV2 (0x8u << 4)
#define RCC_CFGR_PPRE1_MASK (7u << 8)
#define RCC_CFGR_PPRE2_MASK (7u << 11)
#define RCC_CFGR_PPRE2_DIV2 (4u << 11)
#define RCC_PLLCFGR D6_REG(RCC_BASE + 0x0Cu)
#define RCC_PLLCFGR_PLLSRC_HSI (2u << 0)
#define RCC_PLLCFGR_PLLSRC_HSE (3u << 0)
#define RCC_PLLCFGR_PLLM_SHIFT 4 /* value M-1, 4 bits */
#define RCC_PLLCFGR_PLLN_SHIFT 8 /* value N, 7 bits, 8..127 */
#define RCC_PLLCFGR_PLLQEN (1u << 20)
#define RCC_PLLCFGR_PLLQ_SHIFT 21 /* 00 /2, 01 /4, 10 /6, 11 /8 */
#define RCC_PLLCFGR_PLLREN (1u << 24)
#define RCC_PLLCFGR_PLLR_SHIFT 25 /* 00 /2, 01 /4, 10 /6, 11 /8 */
#define RCC_AHB2ENR D6_REG(RCC_BASE + 0x4Cu)
#define RCC_AHB2ENR_GPIOAEN (1u << 0)
#define RCC_AHB2ENR_GPIOBEN (1u << 1)
#define RCC_APB1ENR1 D6_REG(RCC_BASE + 0x58u)
#define RCC_APB1ENR1_TIM2EN (1u << 0)
#define RCC_APB1ENR1_FDCANEN (1u << 25)
#define RCC_APB1ENR1_PWREN (1u << 28)
#define RCC_APB2ENR D6_REG(RCC_BASE + 0x60u)
#define RCC_APB2ENR_SPI1EN (1u << 12)
#define RCC_CCIPR D6_REG(RCC_BASE + 0x88u)
#define RCC_CCIPR_FDCANSEL_MASK (3u << 24)
#define RCC_CCIPR_FDCANSEL_PCLK1 (2u << 24)
#define RCC_CSR D6_REG(RCC_BASE + 0x94u)
#define RCC_CSR_IWDGRSTF (1u << 29)
#define RCC_CSR_SFTRSTF (1u << 28)
#define RCC_CSR_RMVF (1u << 23)

/* ---- PWR (0x4000 7000) -------------------------------------------------- */
#define PWR_BASE 0x40007000u
#define PWR_CR1 D6_REG(PWR_BASE + 0x00u)
#define PWR_CR1_VOS_MASK (3u << 9)
#define PWR_CR1_VOS_RANGE1 (1u << 9)
#define PWR_SR2 D6_REG(PWR_BASE + 0x14u)
#define PWR_SR2_VOSF (1u << 10)
#define PWR_CR5 D6_REG(PWR_BASE + 0x80u)
#define PWR_CR5_R1MODE (1u << 8) /* 0 = range 1 boost mode (up to 170 MHz) */

/* ---- FLASH interface (0x4002 2000) ------------------------------------- */
#define FLASH_R_BASE 0x40022000u
#define FLASH_ACR D6_REG(FLASH_R_BASE + 0x00u)
#define FLASH_ACR_LATENCY_MASK (0xFu << 0)
#define FLASH_ACR_PRFTEN (1u << 8)
#define FLASH_ACR_ICEN (1u << 9)
#define FLASH_ACR_DCEN (1u << 10)
#define FLASH_KEYR D6_REG(FLASH_R_BASE + 0x08u)
#define FLASH_KEY1 0x45670123u
#define FLASH_KEY2 0xCDEF89ABu
#define FLASH_SR D6_REG(FLASH_R_BASE + 0x10u)
#define FLASH_SR_EOP (1u << 0)
#define FLASH_SR_ERRORS \
  0xC3FAu /* OPERR PROGERR WRPERR PGAERR SIZERR PGSERR MISSERR FASTERR RDERR OPTVERR */
#define FLASH_SR_BSY (1u << 16)
#define FLASH_CR D6_REG(FLASH_R_BASE + 0x14u)
#define FLASH_CR_PG (1u << 0)
#define FLASH_CR_PER (1u << 1)
#define FLASH_CR_PNB_SHIFT 3
#define FLASH_CR_PNB_MASK (0x7Fu << 3)
#define FLASH_CR_STRT (1u << 16)
#define FLASH_CR_LOCK (1u << 31)

/* ---- GPIO (A 0x4800 0000, B 0x4800 0400) -------------------------------- */
#define GPIOA_BASE 0x48000000u
#define GPIOB_BASE 0x48000400u
#define GPIO_MODER(b) D6_REG((b) + 0x00u)
#define GPIO_OSPEEDR(b) D6_REG((b) + 0x08u)
#define GPIO_PUPDR(b) D6_REG((b) + 0x0Cu)
#define GPIO_BSRR(b) D6_REG((b) + 0x18u)
#define GPIO_AFRL(b) D6_REG((b) + 0x20u)
#define GPIO_AFRH(b) D6_REG((b) + 0x24u)
#define GPIO_MODE_OUTPUT 1u
#define GPIO_MODE_AF 2u

/* ---- TIM2, 32-bit general purpose timer (0x4000 0000) ------------------- */
#define TIM2_BASE 0x40000000u
#define TIM2_CR1 D6_REG(TIM2_BASE + 0x00u)
#define TIM_CR1_CEN (1u << 0)
#define TIM2_SR D6_REG(TIM2_BASE + 0x10u)
#define TIM_SR_CC1IF (1u << 1)
#define TIM2_EGR D6_REG(TIM2_BASE + 0x14u)
#define TIM_EGR_UG (1u << 0)
#define TIM2_CNT D6_REG(TIM2_BASE + 0x24u)
#define TIM2_PSC D6_REG(TIM2_BASE + 0x28u)
#define TIM2_ARR D6_REG(TIM2_BASE + 0x2Cu)
#define TIM2_CCR1 D6_REG(TIM2_BASE + 0x34u)

/* ---- DBGMCU (0xE004 2000): peripherals frozen while the core is halted -- */
#define DBGMCU_APB1FZR1 D6_REG(0xE0042000u + 0x08u)
#define DBGMCU_APB1FZR1_DBG_IWDG_STOP (1u << 12)

/* ---- IWDG (0x4000 3000), clocked by LSI 32 kHz -------------------------- */
#define IWDG_BASE 0x40003000u
#define IWDG_KR D6_REG(IWDG_BASE + 0x00u)
#define IWDG_KEY_START 0xCCCCu
#define IWDG_KEY_RELOAD 0xAAAAu
#define IWDG_KEY_UNLOCK 0x5555u
#define IWDG_PR D6_REG(IWDG_BASE + 0x04u)
#define IWDG_RLR D6_REG(IWDG_BASE + 0x08u)
#define IWDG_SR D6_REG(IWDG_BASE + 0x0Cu)

/* ---- SPI1 (0x4001 3000) -------------------------------------------------- */
#define SPI1_BASE 0x40013000u
#define SPI1_CR1 D6_REG(SPI1_BASE + 0x00u)
#define SPI_CR1_CPHA (1u << 0)
#define SPI_CR1_CPOL (1u << 1)
#define SPI_CR1_MSTR (1u << 2)
#define SPI_CR1_BR_SHIFT 3 /* f_PCLK / 2^(BR+1) */
#define SPI_CR1_SPE (1u << 6)
#define SPI_CR1_SSI (1u << 8)
#define SPI_CR1_SSM (1u << 9)
#define SPI1_CR2 D6_REG(SPI1_BASE + 0x04u)
#define SPI_CR2_DS_8BIT (7u << 8)
#define SPI_CR2_FRXTH (1u << 12)
#define SPI1_SR D6_REG(SPI1_BASE + 0x08u)
#define SPI_SR_RXNE (1u << 0)
#define SPI_SR_TXE (1u << 1)
#define SPI_SR_OVR (1u << 6)
#define SPI_SR_BSY (1u << 7)
#define SPI1_DR8 \
  (*(volatile uint8_t *)(uintptr_t)(SPI1_BASE + 0x0Cu)) /* byte access: 8-bit frames */

/* ---- FDCAN1 (0x4000 6400) and its message RAM (0x4000 A400) ------------- */
#define FDCAN1_BASE 0x40006400u
#define FDCAN_DBTP D6_REG(FDCAN1_BASE + 0x0Cu)
#define FDCAN_DBTP_TDC (1u << 23)
#define FDCAN_TEST D6_REG(FDCAN1_BASE + 0x10u)
#define FDCAN_TEST_LBCK (1u << 4)
#define FDCAN_CCCR D6_REG(FDCAN1_BASE + 0x18u)
#define FDCAN_CCCR_INIT (1u << 0)
#define FDCAN_CCCR_CCE (1u << 1)
#define FDCAN_CCCR_MON (1u << 5)
#define FDCAN_CCCR_DAR (1u << 6)
#define FDCAN_CCCR_TEST (1u << 7)
#define FDCAN_CCCR_FDOE (1u << 8)
#define FDCAN_CCCR_BRSE (1u << 9)
#define FDCAN_NBTP D6_REG(FDCAN1_BASE + 0x1Cu)
#define FDCAN_ECR D6_REG(FDCAN1_BASE + 0x40u)
#define FDCAN_PSR D6_REG(FDCAN1_BASE + 0x44u)
#define FDCAN_PSR_BO (1u << 7)
#define FDCAN_TDCR D6_REG(FDCAN1_BASE + 0x48u)
#define FDCAN_IR D6_REG(FDCAN1_BASE + 0x50u)
#define FDCAN_RXGFC D6_REG(FDCAN1_BASE + 0x80u)
#define FDCAN_RXGFC_LSS_SHIFT 16 /* number of standard filter elements, 0..28 */
#define FDCAN_RXGFC_ANFS_REJECT (2u << 4)
#define FDCAN_RXGFC_ANFE_REJECT (2u << 2)
#define FDCAN_RXGFC_RRFS (1u << 1)
#define FDCAN_RXGFC_RRFE (1u << 0)
#define FDCAN_RXF0S D6_REG(FDCAN1_BASE + 0x90u)
#define FDCAN_RXF0S_F0FL_MASK 0xFu
#define FDCAN_RXF0S_F0GI_SHIFT 8
#define FDCAN_RXF0S_RF0L (1u << 25)
#define FDCAN_RXF0A D6_REG(FDCAN1_BASE + 0x94u)
#define FDCAN_TXBC D6_REG(FDCAN1_BASE + 0xC0u)
#define FDCAN_TXBC_TFQM (1u << 24) /* 0 = FIFO mode */
#define FDCAN_TXFQS D6_REG(FDCAN1_BASE + 0xC4u)
#define FDCAN_TXFQS_TFQPI_SHIFT 16
#define FDCAN_TXFQS_TFQF (1u << 21)
#define FDCAN_TXBAR D6_REG(FDCAN1_BASE + 0xCCu)

/* Fixed message RAM layout of FDCAN1 (RM0440): word offsets from 0x4000A400. */
#define SRAMCAN_BASE 0x4000A400u
#define SRAMCAN_FLS_OFF 0x000u /* 28 standard filters, 1 word each */
#define SRAMCAN_FLE_OFF 0x070u /* 8 extended filters, 2 words each */
#define SRAMCAN_RF0_OFF 0x0B0u /* Rx FIFO 0: 3 elements of 18 words */
#define SRAMCAN_RF1_OFF 0x188u /* Rx FIFO 1: 3 elements of 18 words */
#define SRAMCAN_TEF_OFF 0x260u /* Tx event FIFO: 3 elements of 2 words */
#define SRAMCAN_TFQ_OFF 0x278u /* Tx FIFO/queue: 3 elements of 18 words */
#define SRAMCAN_BYTES 0x350u
#define SRAMCAN_ELEM_BYTES 72u /* 2 header words + 64 data bytes */
#define SRAMCAN_FLS_NBR 28u
#define SRAMCAN_RF0_NBR 3u
#define SRAMCAN_TFQ_NBR 3u

#endif /* D6_STM32G431_REGS_H */
