#!/usr/bin/env bash
# How much of each acceptance result of the biped networks survives small changes of their
# tuned values: for every network and condition, 20 copies with every tune(...) value moved
# by 0.1 % of its range (`spinal run --robustness 20`), and how many walk the whole time.
# Prints a Markdown table. Deterministic: the copies are drawn from each network's seed.
# Usage: benches/robustness.sh [NETWORK.snn ...]   (default: the two biped networks)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/spinal
nets=("$@")
[ ${#nets[@]} -eq 0 ] && nets=(networks/biped.snn networks/biped_sturdy.snn)
conditions=("flat 30" "obstacle 30" "slope:5 20" "slope:-5 20")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '| condition |'
for n in "${nets[@]}"; do printf ' %s |' "$(basename "$n")"; done
printf '\n|---|'
for _ in "${nets[@]}"; do printf -- '---|'; done
printf '\n'
for c in "${conditions[@]}"; do
  read -r terrain duration <<<"$c"
  printf '| %s, %s s |' "$terrain" "$duration"
  for n in "${nets[@]}"; do
    "$bin" run "$n" --terrain "$terrain" --duration "$duration" --robustness 20 \
      --out "$out/run" --quiet >/dev/null 2>&1 || true
    walked=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['walked'])" "$out/run/robustness.json")
    printf ' %s of 20 |' "$walked"
  done
  printf '\n'
done
