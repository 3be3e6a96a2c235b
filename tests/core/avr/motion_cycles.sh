#!/bin/sh
# Builds tests/core/avr/motion_cycles.cpp against the atmega1284p copy of the core and prints its
# simavr cycle table. Usage: tests/core/avr/motion_cycles.sh [ebug build dir, default build/ebug]
# (configure it first: cmake --preset ebug -B <dir>).
set -eu
root=$(cd "$(dirname "$0")/../../.." && pwd)
build=${1:-$root/build/ebug}
cmake --build "$build" --target ebug_core_atmega1284p ebug-avr-cycles >/dev/null
out=$build/motion-cycles
mkdir -p "$out"
flags="-mmcu=atmega1284p -Os -DF_CPU=32000000UL -ffunction-sections -fdata-sections -fshort-enums"
avr-g++ $flags -std=c++14 -fno-exceptions -fno-rtti -fno-threadsafe-statics -I"$root/common/include" \
  -I"$root/tests/avr/include" -c "$root/tests/core/avr/motion_cycles.cpp" -o "$out/motion_cycles.o"
avr-gcc $flags -I"$root/tests/avr/include" -I/usr/include/simavr/avr -c "$root/tests/avr/include/bench_mcu.c" \
  -o "$out/bench_mcu.o"
avr-g++ -mmcu=atmega1284p -Wl,--gc-sections -Wl,--undefined=_mmcu,--section-start=.mmcu=0x910000 \
  "$out/motion_cycles.o" "$out/bench_mcu.o" "$build/common/libebug_core_atmega1284p.a" -lm -o "$out/motion_cycles.elf"
"$build/bin/ebug-avr-cycles" "$out/motion_cycles.elf"
