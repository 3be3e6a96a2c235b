#!/usr/bin/env bash
# ebug-eeprom make --key-file: signing on in the image's key block, shown without the key; a key
# file others can read, or a bad one, is refused and leaves no image.
set -u
tool="$1"
failures=0
check() {  # check <description> <condition...>
  local what="$1"; shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; failures=$((failures + 1)); fi
}
dir="$(mktemp -d)"; trap 'rm -rf "$dir"' EXIT
key=2b7e151628aed2a6abf7158809cf4f3c
echo "$key" >"$dir/key"; chmod 600 "$dir/key"

out="$("$tool" make --set robot_id=2 --key-file "$dir/key" -o "$dir/r2.eep")"; rc=$?
check "make --key-file: exit 0" test "$rc" -eq 0
check "make --key-file: says signing on" grep -q "radio signing on (key not shown)" <<<"$out"
shown="$("$tool" show "$dir/r2.eep")"; rc=$?
check "show: exit 0" test "$rc" -eq 0
check "show: signing on" grep -q "^radio signing: on (key set, not shown)$" <<<"$shown"
check "show: robot_id kept" grep -q "^robot_id = 2$" <<<"$shown"
check "the key is printed nowhere" test -z "$(grep -i "2b7e1516\|2b 7e" <<<"$out$shown")"
plain="$("$tool" make -o "$dir/plain.eep" >/dev/null && "$tool" show "$dir/plain.eep")"
check "show without a key block: signing off" grep -q "^radio signing: off$" <<<"$plain"

chmod 644 "$dir/key"
err="$("$tool" make --key-file "$dir/key" -o "$dir/bad.eep" 2>&1)"; rc=$?
check "key file readable by others: exit 1" test "$rc" -eq 1
check "key file readable by others: names it and says chmod 600" grep -q "key file $dir/key: mode 0644.*chmod 600" <<<"$err"
check "no image left behind" test ! -e "$dir/bad.eep"
echo "not a key" >"$dir/key2"; chmod 600 "$dir/key2"
err="$("$tool" make --key-file "$dir/key2" -o "$dir/bad.eep" 2>&1)"; rc=$?
check "bad key file: exit 1 naming the line" grep -q "line 1: a key is 32 hexadecimal digits" <<<"$err"

echo "$failures failure(s)"
test "$failures" -eq 0
