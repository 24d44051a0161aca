#include "g4.h"
#include "regs.h"

/* Chip selects PB0..PB5 (encoders 1..6). */
#define CS_PORT GPIOB_BASE
#define CS_FIRST_PIN 0u
#define SPI_TIMEOUT_POLLS 20000u /* ≫ one byte at 664 kHz (12 µs = ~2000 cycles) */

static void gpio_af(uint32_t port, unsigned pin, unsigned af) {
  GPIO_MODER(port) = (GPIO_MODER(port) & ~(3u << (2u * pin))) | (GPIO_MODE_AF << (2u * pin));
  GPIO_OSPEEDR(port) |= 2u << (2u * pin);
  if (pin < 8u) {
    GPIO_AFRL(port) = (GPIO_AFRL(port) & ~(0xFu << (4u * pin))) | ((uint32_t)af << (4u * pin));
  } else {
    const unsigned p = pin - 8u;
    GPIO_AFRH(port) = (GPIO_AFRH(port) & ~(0xFu << (4u * p))) | ((uint32_t)af << (4u * p));
  }
}

void g4_spi_init(void) {
  RCC_AHB2ENR |= RCC_AHB2ENR_GPIOAEN | RCC_AHB2ENR_GPIOBEN;
  RCC_APB2ENR |= RCC_APB2ENR_SPI1EN;
  (void)RCC_APB2ENR;
  gpio_af(GPIOA_BASE, 5u, 5u);
  gpio_af(GPIOA_BASE, 6u, 5u);
  gpio_af(GPIOA_BASE, 7u, 5u);
  GPIO_PUPDR(GPIOA_BASE) = (GPIO_PUPDR(GPIOA_BASE) & ~(3u << 12)) | (1u << 12); /* MISO pull-up */
  for (unsigned i = 0; i < 6u; ++i) {
    const unsigned pin = CS_FIRST_PIN + i;
    GPIO_BSRR(CS_PORT) = 1u << pin; /* high before it becomes an output */
    GPIO_MODER(CS_PORT) =
        (GPIO_MODER(CS_PORT) & ~(3u << (2u * pin))) | (GPIO_MODE_OUTPUT << (2u * pin));
  }
  SPI1_CR1 = 0;
  SPI1_CR2 = SPI_CR2_DS_8BIT | SPI_CR2_FRXTH; /* RXNE at 8 bits */
  SPI1_CR1 = SPI_CR1_MSTR | SPI_CR1_CPHA | SPI_CR1_SSM | SPI_CR1_SSI |
             ((uint32_t)G4_SPI_BR << SPI_CR1_BR_SHIFT);
  SPI1_CR1 |= SPI_CR1_SPE;
}

static bool wait_flag(uint32_t flag) {
  for (uint32_t i = 0; i < SPI_TIMEOUT_POLLS; ++i)
    if (SPI1_SR & flag) return true;
  return false;
}

bool g4_spi_xfer(unsigned cs, const uint8_t *tx, uint8_t *rx, size_t n) {
  if (cs >= 6u) return false;
  while (SPI1_SR & SPI_SR_RXNE) (void)SPI1_DR8; /* drain */
  GPIO_BSRR(CS_PORT) = 1u << (16u + CS_FIRST_PIN + cs);
  g4_delay_us(G4_SPI_GAP_US);
  bool ok = true;
  for (size_t i = 0; i < n && ok; ++i) {
    ok = wait_flag(SPI_SR_TXE);
    if (!ok) break;
    SPI1_DR8 = tx[i];
    ok = wait_flag(SPI_SR_RXNE);
    if (!ok) break;
    rx[i] = SPI1_DR8;
    g4_delay_us(G4_SPI_GAP_US);
  }
  for (uint32_t i = 0; i < SPI_TIMEOUT_POLLS && (SPI1_SR & SPI_SR_BSY); ++i) {
  }
  GPIO_BSRR(CS_PORT) = 1u << (CS_FIRST_PIN + cs);
  return ok;
}
