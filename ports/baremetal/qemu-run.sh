#!/usr/bin/env bash
# qemu-run.sh MACHINE ELF - run a bare-metal Cortex-M program under qemu-system-arm with
# semihosting (stdout, stderr and the exit status come through) and a time limit.
# MACHINE: mps2-an386 (Cortex-M4F) or mps2-an385 (Cortex-M3, which runs the Cortex-M0 build:
# ARMv6-M code is ARMv7-M code; the microbit's 16 KB of RAM is too small for the tests).
# The exit status is the program's (main's return value, exit(n), 128 + exception number on a
# fault); 124 when HK_QEMU_TIMEOUT seconds (default 600) pass first.
# -icount shift=0,sleep=off: one instruction is one nanosecond of virtual time and idle time
# (WFI) is skipped, so SysTick (25 MHz on MPS2: 40 instructions per count) counts
# instructions and interrupt timing repeats exactly, independent of the host and its load
# (on host time SysTick readings are coarse and vary, and test_bm_tick's would too).
# HK_QEMU_ARGS adds options (e.g. -plugin for an instruction-count plugin).
set -uo pipefail
if [ $# -ne 2 ]; then
  echo "usage: qemu-run.sh MACHINE ELF (programs take no arguments)" >&2
  exit 2
fi
machine=$1 elf=$2
# shellcheck disable=SC2086
exec timeout --kill-after=10 "${HK_QEMU_TIMEOUT:-600}" qemu-system-arm -M "$machine" -nographic \
  -monitor none -serial none -icount shift=0,sleep=off -semihosting-config enable=on,target=native \
  ${HK_QEMU_ARGS:-} -kernel "$elf" </dev/null
