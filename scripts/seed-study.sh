#!/usr/bin/env bash
# The seed study, from a fresh Debian 12 machine: install dependencies, build, run the paper's
# wheelset passage on the linear and the non-linear ERS track, and draw the paper's figures.
# Results: results/seed/ (linear/, nonlinear/, summary_table.csv, frf/, lab/, fit/, figures/*.png).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/results/seed}"
bash "$root/scripts/install-deps.sh"
# Only what the study runs: the command line and the laws its scenarios load (zener_preload; the
# FRF's linear reference kelvin_voigt). The tests build in the test command (scripts/test.sh).
bash "$root/scripts/build.sh" trackdyn trackdyn_plugin_zener_preload trackdyn_plugin_kelvin_voigt
"$root/build/app/trackdyn" run "$root/scenarios/seed/study.toml" --out "$out"
# Fig. 5: receptance of 1 m of ERS with the rail mass (time domain + linearised); ~20-60 s.
"$root/build/app/trackdyn" frf "$root/scenarios/seed/ers_frf.toml" --out "$out/frf" --quiet
bash "$root/scenarios/seed/figures/make_figures.sh" "$out"
# The lab side (§2-3.1): the paper's test matrix on the virtual bench (Fig. 2), then the
# identification round trip by eq. (2) with a 2 % noise study (Fig. 4 analogue: fit/fit.png).
"$root/build/app/trackdyn" lab "$root/scenarios/seed/ers_lab.toml" --out "$out/lab" --quiet
gnuplot -e "table='$out/lab/table.csv'; out='$out/figures'" "$root/scenarios/seed/figures/fig02_lab_table.gp"
cp "$root/scenarios/seed/figures/fig02_lab_table.gp" "$out/figures/"
"$root/build/app/trackdyn" fit "$out/lab/table.csv" --config "$root/scenarios/seed/ers_fit.toml" --out "$out/fit"
cp "$out/fit/fit.png" "$out/figures/fig04_fit.png"
echo
echo "seed study: tables in $out/summary_table.csv, lab table in $out/lab/table.csv, fit in $out/fit/, figures in $out/figures/"
