#!/usr/bin/env bash
# The seed study, from a fresh Debian 12 machine: install dependencies, build, run the paper's
# wheelset passage on the linear and the non-linear ERS track, and draw the paper's figures.
# Results: results/seed/ (linear/, nonlinear/, summary_table.csv, figures/*.png).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/results/seed}"
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
"$root/build/app/trackdyn" run "$root/scenarios/seed/study.toml" --out "$out"
bash "$root/scenarios/seed/figures/make_figures.sh" "$out"
echo
echo "seed study: tables in $out/summary_table.csv, figures in $out/figures/"
