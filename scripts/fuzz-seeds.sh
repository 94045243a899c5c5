#!/usr/bin/env bash
# Seed corpora for `make fuzz`, from the test data in the repository and ../shared/testdata when
# it is there: one folder per fuzz target under $1 (default target/fuzz/seeds). Files over 1 MB
# are left out (libFuzzer mutates small inputs best). The obj target's seeds are an OBJ, a NUL
# byte and the first MTL it names (fuzz/fuzz_targets/obj.rs).
set -euo pipefail
out=${1:-target/fuzz/seeds}
roots=(tests/data)
[ -d ../shared/testdata ] && roots+=(../shared/testdata)
rm -rf "$out"
mkdir -p "$out"/{obj,gltf,image,input_script,font_layout}
small() { [ "$(stat -c %s "$1")" -le 1048576 ]; }
n=0
while IFS= read -r -d '' f; do
  small "$f" || continue
  n=$((n + 1))
  lib=$(grep -m1 -a '^mtllib ' "$f" | sed 's/^mtllib //; s/\r$//' || true)
  { cat "$f"; if [ -n "$lib" ] && [ -f "$(dirname "$f")/$lib" ]; then printf '\0'; cat "$(dirname "$f")/$lib"; fi; } > "$out/obj/$n.obj"
done < <(find "${roots[@]}" -name '*.obj' -print0)
while IFS= read -r -d '' f; do
  small "$f" && cp "$f" "$out/gltf/$(echo "$f" | md5sum | cut -c1-12)-$(basename "$f")"
done < <(find "${roots[@]}" \( -name '*.gltf' -o -name '*.glb' \) -print0)
while IFS= read -r -d '' f; do
  small "$f" && cp "$f" "$out/image/$(echo "$f" | md5sum | cut -c1-12)-$(basename "$f")"
done < <(find "${roots[@]}" assets \( -name '*.png' -o -name '*.jpg' -o -name '*.jpeg' \) -print0)
cp tests/data/input/* "$out/input_script/"
printf 'frame 1 press W\nframe 3 click left 10 20\nframe 4 wheel 1 -2\nframe 5 mouse-move 3 4\n' > "$out/input_script/all.txt"
# font_layout: cell, origin, stride, first, per_row, count, atlas width and height, scale, text.
printf '\x08\0\0\0\x08\0\0\0\0\0\0\0\0\0\0\0\x08\0\0\0\x08\0\0\0\0\0\0\0\x10\0\0\0\0\x01\0\0\x80\0\0\0\x80\0\0\0\x02\0\0\0hello\nworld' > "$out/font_layout/builtin"
printf '\x10\0\0\0\x10\0\0\0\0\0\0\0\0\0\0\0\x10\0\0\0\x10\0\0\0\x20\0\0\0\x08\0\0\0\x60\0\0\0\x80\0\0\0\xc0\0\0\0\x03\0\0\0caf\xc3\xa9' > "$out/font_layout/grid"
for t in obj gltf image input_script font_layout; do echo "fuzz seeds: $t $(ls "$out/$t" | wc -l)"; done
