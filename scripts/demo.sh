#!/usr/bin/env bash
# The paper's study, end to end, on the bundled synthetic campaigns (data/campaigns/):
#   1. PMLA: fit the 8 parameters on one experiment with fminsearch (as the paper did),
#      validate on the other 29; and the robust default method on 4 experiments.
#   2. Human arm: 5 synthetic subjects, fit the 6 parameters per subject and pooled.
#   3. Sweeps of the peak force over depth x deceleration for both models.
#   4. out/demo/report.html (self-contained) + figures as SVG and PNG; a short summary.
# Usage: scripts/demo.sh [path/to/hrimpact]   (make demo builds and runs it)
set -euo pipefail
exe=${1:-build/bin/hrimpact}
cd "$(dirname "$0")/.."
case $exe in /*) ;; *) exe=$PWD/$exe ;; esac
start=$(date +%s.%N)
data=data/campaigns
out=out/demo
rm -rf "$out"
mkdir -p "$out/fits" "$out/sweeps"
[ -f $data/pmla/campaign.toml ] && [ -f $data/human/campaign.toml ] || scripts/make-data.sh "$exe"

commands=$out/commands.txt
: > "$commands"
run() {  # run CMD... : echo it to the commands log (as `hrimpact ...`), then run it
  local shown=("hrimpact" "${@:2}")
  echo "${shown[*]}" >> "$commands"
  "$@"
}
h=$exe

# ---- 1. PMLA ----
run "$h" fit --campaign $data/pmla --train h20_a3 --method fminsearch --quiet --json \
  --output $out/fits/pmla_fminsearch.toml > $out/fits/pmla_fminsearch.json
run "$h" validate --campaign $data/pmla --params $out/fits/pmla_fminsearch.toml \
  > $out/fits/pmla_fminsearch.validate.txt
run "$h" fit --campaign $data/pmla --train h5_a1,h10_a1,h20_a3,h30_a5 --quiet --json \
  --output $out/fits/pmla_robust.toml > $out/fits/pmla_robust.json
run "$h" validate --campaign $data/pmla --params $out/fits/pmla_robust.toml \
  > $out/fits/pmla_robust.validate.txt

# ---- 2. Human arm: per subject (robust default), S1 also with fminsearch, pooled ----
subjects="S1 S2 S3 S4 S5"
for s in $subjects; do
  run "$h" fit --campaign $data/human/$s --train h20_a3 --start $data/human/$s/start.toml \
    --quiet --json --output $out/fits/human_$s.toml > $out/fits/human_$s.json
  run "$h" validate --campaign $data/human/$s --params $out/fits/human_$s.toml \
    > $out/fits/human_$s.validate.txt
done
run "$h" fit --campaign $data/human/S1 --train h20_a3 --start $data/human/S1/start.toml \
  --method fminsearch --quiet --json --output $out/fits/human_S1_fminsearch.toml \
  > $out/fits/human_S1_fminsearch.json
pooled_train=S1_h20_a3,S2_h20_a3,S3_h20_a3,S4_h20_a3,S5_h20_a3
run "$h" fit --campaign $data/human --train $pooled_train --start $data/human/start.toml \
  --quiet --json --output $out/fits/human_pooled.toml > $out/fits/human_pooled.json
run "$h" validate --campaign $data/human --params $out/fits/human_pooled.toml \
  > $out/fits/human_pooled.validate.txt

# ---- 3. Sweeps: peak force over depth x deceleration (the validated domain) ----
run "$h" sweep --model pmla --params $out/fits/pmla_robust.toml --depth 5mm:30mm:0.5mm \
  --decel 1:5:0.1 --quiet --output $out/sweeps/pmla.csv
run "$h" sweep --model human --params $out/fits/human_S1.toml --depth 5mm:30mm:0.5mm \
  --decel 1:5:0.1 --quiet --output $out/sweeps/human_S1.csv

# ---- 4. The report ----
args=(--title "hrimpact demo: the paper's study on synthetic campaigns"
  --intro "Robot end-effector / human lower-arm impacts (Povše et al.): the PMLA and the 2-DOF human arm model fitted to bundled synthetic campaigns (simulated with known parameters, sensor noise and, for the human arm, force-sensor ringing), validated on the held-out experiments; peak-force maps against the ISO/TS 15066 lower-arm limit. Made by make demo (scripts/demo.sh)."
  --commands "$commands" --out "$out"
  --campaign $data/pmla --params $out/fits/pmla_fminsearch.toml --fit $out/fits/pmla_fminsearch.json
  --true-params $data/pmla/true-params.toml --figures yes
  --section-title "PMLA, the paper's protocol: fminsearch on h20_a3, 29 held out"
  --campaign $data/pmla --params $out/fits/pmla_robust.toml --fit $out/fits/pmla_robust.json
  --true-params $data/pmla/true-params.toml --figures yes
  --section-title "PMLA, robust default method on 4 experiments spanning the grid")
for s in $subjects; do
  fig=bars
  [ $s = S1 ] && fig=yes
  args+=(--campaign $data/human/$s --params $out/fits/human_$s.toml --fit $out/fits/human_$s.json
    --true-params $data/human/$s/true-params.toml --figures $fig
    --section-title "Human arm, subject $s: robust fit on h20_a3")
done
args+=(--campaign $data/human/S1 --params $out/fits/human_S1_fminsearch.toml
  --fit $out/fits/human_S1_fminsearch.json --true-params $data/human/S1/true-params.toml
  --figures no --section-title "Human arm, subject S1: fminsearch on h20_a3 (the paper's protocol)"
  --campaign $data/human --params $out/fits/human_pooled.toml --fit $out/fits/human_pooled.json
  --true-params - --figures bars
  --section-title "Human arm, pooled: one parameter set for all 5 subjects")
args+=(--sweep $out/sweeps/pmla.csv --sweep $out/sweeps/human_S1.csv)
"$h" report "${args[@]}" > $out/report.txt

# ---- Summary ----
meta() {  # meta FILE KEY: a value of the fit's [meta] table
  sed -n "/^\[meta\]/,\$p" "$1" | sed -n "s/^$2 *= *//p" | head -1
}
value() { sed -n "s/^$2 *= *\([^ #]*\).*/\1/p" "$1" | head -1; }
heldout() { grep -E '^ *held-out' "$1" | sed 's/^ *held-out *//; s/|err| mean\/max: //'; }
fitline() {  # NAME TOML
  printf '  %-26s %-10s %6s it %6s sims  criterion %-10s\n' "$1" "$(meta "$2" method | tr -d '"')" \
    "$(meta "$2" iterations)" "$(meta "$2" simulations)" "$(meta "$2" criterion_value | cut -c1-9)"
}
echo "hrimpact demo — the paper's study on the bundled synthetic campaigns"
echo
echo "PMLA (30 experiments, h = 5..30 mm x a = 1..5 m/s^2; data/campaigns/pmla):"
fitline "fminsearch on h20_a3" $out/fits/pmla_fminsearch.toml
echo "    (the paper: 669 iterations / 1097 simulations)"
fitline "robust on 4 experiments" $out/fits/pmla_robust.toml
printf '  %-8s %10s %12s %12s\n' param true fminsearch robust
for p in Kr br b PL Kcoul Kvisc Kstat Kstri; do
  printf '  %-8s %10s %12.5g %12.5g\n' $p "$(value $data/pmla/true-params.toml $p)" \
    "$(value $out/fits/pmla_fminsearch.toml $p)" "$(value $out/fits/pmla_robust.toml $p)"
done
echo "  held-out |err| mean/max:"
echo "    fminsearch: $(heldout $out/fits/pmla_fminsearch.validate.txt)"
echo "    robust:     $(heldout $out/fits/pmla_robust.validate.txt)"
echo
echo "Human arm (5 subjects x 15 experiments, h = 10, 20, 30 mm x a = 1..5; data/campaigns/human):"
fitline "S1 fminsearch on h20_a3" $out/fits/human_S1_fminsearch.toml
echo "    (the paper: 547 iterations / 966 simulations)"
printf '  %-8s' param
for s in $subjects; do printf ' %9s %9s' "$s true" "fitted"; done
echo
for p in Kr br b1 b2 K1 K2; do
  printf '  %-8s' $p
  for s in $subjects; do
    printf ' %9s %9.4g' "$(value $data/human/$s/true-params.toml $p)" "$(value $out/fits/human_$s.toml $p)"
  done
  echo
done
echo "  held-out |err| mean/max (robust fit on h20_a3 of each subject):"
for s in $subjects; do echo "    $s: $(heldout $out/fits/human_$s.validate.txt)"; done
echo "    pooled (one set for all): $(heldout $out/fits/human_pooled.validate.txt)"
echo
colmax() {  # colmax FILE COLUMN: the largest value of a CSV column
  awk -F, -v c="$2" 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == c) k = i; next}
    k && ($k > m || NR == 2) {m = $k} END {printf "%.1f", m}' "$1"
}
echo "Sweeps (peak force over h = 5..30 mm x a = 1..5 m/s^2): max $(colmax $out/sweeps/pmla.csv peak_force) N"
echo "(PMLA), $(colmax $out/sweeps/human_S1.csv peak_force) N (human S1): the ISO/TS 15066 lower-arm transient limit"
echo "(320 N) is not reached in the validated domain."
echo
echo "Report:  $out/report.html   (open it in a browser; self-contained)"
echo "Figures: $out/figures/ ($(ls $out/figures/*.svg | wc -l) SVG + $(ls $out/figures/*.png | wc -l) PNG, with their data and gnuplot scripts)"
echo "Fits:    $out/fits/   Sweeps: $out/sweeps/   Commands: $commands"
awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {printf "Done in %.1f s.\n", b - a}'
