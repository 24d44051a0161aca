#!/usr/bin/env bash
# Flashes the sensor image to the STM32G431 over SWD (ST-LINK). Used by
# `make flash`; not run in CI. Prefers OpenOCD, falls back to st-flash.
#   make flash                      # build, then flash build/firmware/delta6-fw.elf
#   D6_FLASH_TOOL=st-flash make flash
set -euo pipefail
elf=${1:-build/firmware/delta6-fw.elf}
bin=${elf%.elf}.bin
[ -f "$elf" ] || { echo "flash: $elf not found (run make firmware)"; exit 1; }
tool=${D6_FLASH_TOOL:-}
if [ -z "$tool" ]; then
  if command -v openocd >/dev/null 2>&1; then tool=openocd
  elif command -v st-flash >/dev/null 2>&1; then tool=st-flash
  else
    echo "flash: neither openocd nor st-flash found: apt-get install openocd (or stlink-tools)"
    exit 1
  fi
fi
case "$tool" in
  openocd)
    # The config flash page (0x0801F800) is not touched: program writes only
    # the image's sectors, so zero offsets survive a reflash.
    exec openocd -f interface/stlink.cfg -f target/stm32g4x.cfg \
      -c "program $elf verify reset exit" ;;
  st-flash)
    exec st-flash --reset write "$bin" 0x08000000 ;;
  *) echo "flash: unknown D6_FLASH_TOOL '$tool' (openocd or st-flash)"; exit 1 ;;
esac
