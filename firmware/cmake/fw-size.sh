#!/bin/sh
# Prints the image's flash and RAM use: flash = .isr_vector + .text + .ARM.exidx
# + .data (its load image), RAM = .data + .bss + the reserved stack.
elf=$1
arm-none-eabi-size -A -d "$elf" | awk '
  $1==".isr_vector"||$1==".text"||$1==".ARM.exidx" {flash+=$2}
  $1==".data" {flash+=$2; ram+=$2}
  $1==".bss"||$1==".stack" {ram+=$2}
  $1==".stack" {stack=$2}
  END {printf "firmware: flash %d bytes (goal <= 32768), RAM %d bytes incl. %d stack (goal <= 8192)\n", flash, ram, stack}'
