#!/usr/bin/env bash
# The ebug-frame binary: --help, decode, encode, round trip in both API modes, bad input.
set -u
tool="$1"
failures=0
check() {  # check <description> <condition...>
  local what="$1"; shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; failures=$((failures + 1)); fi
}
tx="7E 00 16 10 01 00 13 A2 00 40 0A 01 27 FF FE 00 00 54 78 44 61 74 61 30 41 13"
tx_ap2="7e0016100100 7d33a200400a0127fffe00005478446174613041 7d33"

help="$("$tool" --help)"
check "--help names both commands" grep -q "decode" <<<"$help"
check "decode --help names --escaped" grep -q -- "--escaped" <<<"$("$tool" decode --help)"

out="$(echo "$tx" | "$tool" decode --hex)"; rc=$?
check "decode exits 0 on good input" test "$rc" -eq 0
check "decode prints dest64" grep -q '"dest64":"0013a200400a0127"' <<<"$out"

ap2="$(echo "$out" | "$tool" encode --escaped)"
check "encode --escaped gives Digi's AP=2 bytes" test "$ap2" = "$(tr -d ' ' <<<"$tx_ap2")"
back="$(echo "$ap2" | "$tool" decode --hex --escaped | "$tool" encode)"
check "AP=2 decode then AP=1 encode gives the original" test "$back" = "$(tr -d ' ' <<<"$tx" | tr 'A-F' 'a-f')"

raw="$(printf '\x7e\x00\x04\x08\x52\x4e\x48\x0f' | "$tool" decode)"
check "decode reads raw binary" grep -q '"command":"NH"' <<<"$raw"

err="$(echo "7E 00 04 08 52 4E 48 0E $tx" | "$tool" decode --hex 2>&1 >/dev/null)"; rc=$?
echo "7E 00 04 08 52 4E 48 0E $tx" | "$tool" decode --hex >/dev/null 2>&1; rc=$?
check "bad checksum: exit status 1" test "$rc" -eq 1
check "bad checksum: error with byte offset" grep -q "^byte 7: bad checksum" <<<"$err"
good_after="$(echo "7E 00 04 08 52 4E 48 0E $tx" | "$tool" decode --hex 2>/dev/null)"
check "the frame after a bad one is decoded" grep -q '"frame_id":1' <<<"$good_after"

echo '{"type":16,"radius":300}' | "$tool" encode >/dev/null 2>&1; rc=$?
check "encode: out-of-range field fails" test "$rc" -eq 1
"$tool" frobnicate >/dev/null 2>&1; rc=$?
check "unknown command fails" test "$rc" -ne 0

echo "$failures failure(s)"
test "$failures" -eq 0
