#!/usr/bin/env bash
# make lint: verilator --lint-only -Wall over every module of rtl/ and rtl/boards/, the 3D board tops and
# pf_bank at the shapes given, under each Verilator given, as parallel jobs (one per core).
#   scripts/lint.sh "SHAPES" VERILATOR...        SHAPES: N:K:MERGE:DIMS ...
# A Verilator whose name is a path inside a Python package (the pinned one) gets VERILATOR_ROOT set to it.
# Every job's output is kept; the first failing job's is printed, and the script exits 1.
set -euo pipefail
cd "$(dirname "$0")/.."
shapes=$1
shift
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

jobs=()
first=$1
for v in "$@"; do
  root=
  case "$v" in */site-packages/verilator/bin/verilator) root=$(dirname "$(dirname "$v")") ;; esac
  run="env ${root:+VERILATOR_ROOT=$root} $v --lint-only -Wall ${root:+--quiet}"
  for s in $shapes; do
    IFS=: read -r n k g d <<< "$s"
    # the largest shapes (N = 16384, K = 64: 7 s each, a third of the lint) under the first Verilator only
    if [ "$v" != "$first" ] && [ "$n" -ge 16384 ]; then continue; fi
    jobs+=("$run -Irtl --top-module pf_bank -GN=$n -GK=$k -GMERGE=$g -GDIMS=$d rtl/*.v")
  done
  for m in $(ls rtl/*.v rtl/boards/*.v | xargs -n1 basename | sed 's/\.v$//'); do
    jobs+=("$run -Irtl -Irtl/boards --top-module $m rtl/*.v rtl/boards/*.v tb/lint/*.v")
  done
  for m in ulx3s_top arty_a7_100t_top; do
    jobs+=("$run -Irtl -Irtl/boards --top-module $m -GN=512 -GDIMS=3 rtl/*.v rtl/boards/*.v tb/lint/*.v")
  done
  for m in pf_mul ulx3s_top; do                         # pf_mul as the ECP5 flow reads it (MULT18X18D)
    jobs+=("$run -DPF_ECP5_DSP -Irtl -Irtl/boards --top-module $m rtl/*.v rtl/boards/*.v tb/lint/*.v tb/cocotb/hdl/MULT18X18D.v")
  done
  jobs+=("$run -DPF_ECP5_DSP -Irtl -Irtl/boards --top-module ulx3s_top -GN=512 -GDIMS=3 rtl/*.v rtl/boards/*.v tb/lint/*.v tb/cocotb/hdl/MULT18X18D.v")
  for m in arty_a7_100t_top nexys_video_top; do         # with the MMCM (xc7_clock)
    jobs+=("$run -Irtl -Irtl/boards --top-module $m -GMHZ=90 rtl/*.v rtl/boards/*.v tb/lint/*.v")
  done
done

i=0
for j in "${jobs[@]}"; do
  printf '%s\0%s\0' "$i" "$j"
  i=$((i + 1))
done | xargs -0 -n 2 -P "$(nproc)" sh -c 'eval "$1" > "'"$out"'/$0.log" 2>&1 || echo "$0" > "'"$out"'/$0.failed"' \
  || true

failed=$(ls "$out" | grep '\.failed$' | sort -n | head -1 || true)
if [ -n "$failed" ]; then
  n=${failed%.failed}
  echo "lint: FAILED: ${jobs[$n]}"
  cat "$out/$n.log"
  exit 1
fi
echo "lint clean: ${#jobs[@]} runs of verilator --lint-only -Wall ($(for v in "$@"; do
  r=; case "$v" in */site-packages/verilator/bin/verilator) r=$(dirname "$(dirname "$v")") ;; esac
  env ${r:+VERILATOR_ROOT=$r} "$v" --version; done | paste -sd, -)): every module of rtl/ and rtl/boards/, the 3D tops (N=512, DIMS=3), the Artix-7 tops with the MMCM (MHZ=90), pf_mul and the ULX3S tops with PF_ECP5_DSP, pf_bank at $shapes (N = 16384 under the first Verilator only)"
