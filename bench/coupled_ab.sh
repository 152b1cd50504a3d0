#!/usr/bin/env bash
# Runs one scene with two elbow binaries in alternating rounds (A B A B ...), so that a slow
# spell of this shared machine cannot favour one side, and prints each run's wall time
# and per-system table, then the mean and best of each binary and the outputs' equality
# (particles.h5 against the first run of A: byte for byte, else dataset by dataset).
#   bench/coupled_ab.sh BIN_A BIN_B [SCENE] [ROUNDS] [-- extra elbow run arguments]
# e.g. bench/coupled_ab.sh /tmp/main/build/elbow build/elbow scenes/hv_bend.toml 2
set -euo pipefail
a=${1:?binary A}
b=${2:?binary B}
scene=${3:-scenes/hv_bend.toml}
rounds=${4:-2}
shift $(($# < 4 ? $# : 4))
[[ ${1:-} == -- ]] && shift
extra=("$@")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
declare -A times
for ((r = 1; r <= rounds; ++r)); do
  for side in A B; do
    bin=$a
    [[ $side == B ]] && bin=$b
    out="$work/$side$r"
    log=$("$bin" run "$scene" --out "$out" --force --threads 2 --quiet "${extra[@]}" 2>&1)
    t=$(sed -n 's/.* in \([0-9.]*\) s wall on .*/\1/p' <<<"$log" | head -1)
    times[$side]+="$t "
    echo "## $side round $r: $bin ($("$bin" --version))"
    grep -E ' s wall on |^particles:|^gas: pressure drop' <<<"$log"
    sed -n '/^time per system:/,/^note:\|^warning:/p' <<<"$log" | grep -vE '^note:|^warning:'
    if [[ $side$r != A1 ]]; then
      if cmp -s "$work/A1/particles.h5" "$out/particles.h5"; then
        echo "particles.h5: byte-identical to A round 1"
      else # the file also records the scene: tell a changed dataset from a changed record
        /usr/bin/python3 - "$work/A1/particles.h5" "$out/particles.h5" <<'EOF_PY'
import sys
import h5py
import numpy as np

def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()])
                     if isinstance(obj, h5py.Dataset) else None)
    return out

a, b = datasets(sys.argv[1]), datasets(sys.argv[2])
same = a.keys() == b.keys() and all(
    np.array_equal(np.atleast_1d(a[k]).view(np.uint8), np.atleast_1d(b[k]).view(np.uint8))
    for k in a)
print("particles.h5: differs from A round 1 in its attributes only (every dataset bitwise equal)"
      if same else "particles.h5: differs from A round 1 (datasets differ)")
EOF_PY
      fi
    fi
    echo
  done
done
for side in A B; do
  python3 - "$side" ${times[$side]} <<'EOF'
import sys
side, ts = sys.argv[1], [float(t) for t in sys.argv[2:]]
print(f"{side}: mean {sum(ts) / len(ts):.1f} s, best {min(ts):.1f} s over {len(ts)} rounds: "
      + ", ".join(f"{t:.1f}" for t in ts))
EOF
done
