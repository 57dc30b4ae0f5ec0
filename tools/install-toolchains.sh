#!/usr/bin/env bash
# Install every toolchain and oracle tether's firmware and CI use, on Debian 12 (or a derivative):
#   AVR:  gcc-avr 5.4.0, avr-libc 2.0.0, binutils-avr (compile, objdump, size)
#   PIC:  gputils 1.4.0 (assembler / linker), Debian's sdcc (its sdcpp, and sdcc-libraries' sources, which
#         float-q compiles expf from), and sdcc 4.2.0 with the pic14 port, which Debian's package
#         lacks: tools/build-sdcc-pic14.sh rebuilds it from Debian's source into a cache (~5 min once)
#   oracles: simavr 1.6 + libsimavr-dev (the ATmega328P reference), gpsim 0.31 (the PIC16F877 one)
#   and what the tests build with: make, gcc, pkg-config, libelf-dev, python3 with venv and pip, and a
#   font for the plots (fonts-dejavu-core).
#
# Usage: tools/install-toolchains.sh [--no-pic-c]    (root or sudo; network for apt and the sdcc source)
#   --no-pic-c   skip the sdcc pic14 build (the committed PIC images still run; only rebuilding them needs it)
# A second run installs nothing new and finds the sdcc cache valid.
set -euo pipefail
cd "$(dirname "$0")/.."

PIC_C=1
for arg in "$@"; do
    case "$arg" in
        --no-pic-c) PIC_C=0 ;;
        -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
        *) echo "unknown option $arg (try --help)" >&2; exit 2 ;;
    esac
done

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

echo "== apt-get: AVR (gcc-avr, avr-libc, binutils-avr), simavr, PIC (gputils, gpsim), build tools"
$SUDO apt-get update -qq
$SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
    make gcc pkg-config gcc-avr avr-libc binutils-avr simavr libsimavr-dev libelf-dev gputils gpsim sdcc \
    python3 python3-venv python3-pip fonts-dejavu-core >/dev/null

if [ "$PIC_C" = 1 ]; then
    echo "== sdcc with the pic14 port (cached)"
    tools/build-sdcc-pic14.sh
fi

echo "== installed:"
avr-gcc --version | head -1
gpasm --version | head -1
simavr --help 2>&1 | head -1 || true
gpsim --version 2>&1 | head -1 || true
