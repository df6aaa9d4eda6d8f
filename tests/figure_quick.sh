#!/bin/bash
# The figures in --quick form: each writes a PNG of the expected size, its SVG, the CSV of
# the numbers drawn and the resolved scenes; a scene reproduces its CSV row; a bad name
# or output directory exits 2; --partial redraws a study without running it; a damaged
# cache of the free-space psi* curve is recomputed; Fig. 2 matches its reference image.  Usage:
# figure_quick.sh HOOKSWIM
set -u
exe=$1
export OPENBLAS_NUM_THREADS=1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
pass=0 fail=0
ok() { echo "PASS: $*"; pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fail=$((fail + 1)); }
png_size() { python3 -c "import struct,sys;d=open(sys.argv[1],'rb').read(24);assert d[:8]==b'\x89PNG\r\n\x1a\n';print('%dx%d'%struct.unpack('>II',d[16:24]))" "$1" 2>/dev/null; }

# name:PNG size:resolved scenes:least CSV rows (the pictures' CSVs are small)
for spec in fig1:800x500:1:1 fig2:1600x500:2:2 fig3:1500x480:3:3 fig4:1600x1000:2:0 fig5:1500x520:2:3 \
            fig6:1000x700:1:3 fig7:1200x480:1:3 fig8:1200x500:1:1 fig9:1200x500:1:1 fig10:800x1000:1:5 \
            outcome-map:1000x1300:4:12 fig8-continued:1200x500:1:3 \
            fig10-continued:800x1000:1:5; do
  IFS=: read -r name size nscenes minrows <<< "$spec"
  if ! out=$("$exe" figure "$name" --quick --out "$dir" 2>&1); then bad "$name --quick: $out"; continue; fi
  echo "$out"
  s=$(png_size "$dir/$name.png")
  [ "$s" = "$size" ] && ok "$name: PNG $s" || bad "$name: PNG '$s' (expected $size)"
  case $name in fig1|fig2|fig4|fig10*) ;; # renders: PNG only
  *) head -c 100 "$dir/$name.svg" | grep -q "<svg\|<?xml" && ok "$name: SVG" || bad "$name: no SVG" ;;
  esac
  rows=$(($(wc -l < "$dir/$name.csv") - 1))
  [ "$rows" -ge "$minrows" ] && ok "$name: CSV with $rows rows" || bad "$name: CSV with $rows rows"
  n=$(ls "$dir/${name}"_*.ini 2>/dev/null | wc -l)
  [ "$n" -eq "$nscenes" ] && ok "$name: $n resolved scenes" || bad "$name: $n scenes (expected $nscenes)"
  grep -q "computed in" "$dir/$name.txt" && ok "$name: summary and time in $name.txt" || bad "$name: no $name.txt"
  # hookswim plot reads the figure's CSV (fig1, fig2: one column of numbers; fig4: no rows: refused, exit 2)
  want=0
  case $name in fig1|fig2|fig4) want=2 ;; esac
  out=$("$exe" plot "$dir/$name.csv" -o "$dir/$name.plot.png" 2>&1)
  rc=$?
  [ $rc -eq $want ] && { [ $want -eq 2 ] || [ -s "$dir/$name.plot.png" ]; } && ok "plot $name.csv: exit $rc: $out" ||
      bad "plot $name.csv: exit $rc (expected $want): $out"
done

# a rendered figure against its reference (tests/regress/fig2_quick.png) through imgdiff's
# tolerant comparison: the close-ups, arrows, scale bars and panel labels where they were
# (after an intended change: cp DIR/fig2.png tests/regress/fig2_quick.png)
ref=$(dirname "${BASH_SOURCE[0]}")/regress/fig2_quick.png
if out=$("$exe" imgdiff "$ref" "$dir/fig2.png" --diff "$dir/fig2.diff.png" 2>&1); then
  ok "fig2 matches its reference ($out)"
else
  bad "fig2 differs from $ref: $out"
fi

# fig6's scene is its point at L^H = 0.2: steady on it gives the CSV's psi*
want=$(awk -F, 'NR > 1 && $1 == 0.2 {print $2}' "$dir/fig6.csv")
got=$("$exe" steady "$dir/fig6_A.ini" 2>/dev/null | python3 -c "import json,sys;print(json.load(sys.stdin)['psi_star'])")
python3 -c "import sys;a,b=float(sys.argv[1]),float(sys.argv[2]);sys.exit(abs(a-b)>1e-6*abs(a))" "$want" "$got" \
  && ok "fig6_A.ini reproduces its row: psi* $got ($want in fig6.csv)" || bad "fig6_A.ini gives psi* '$got', fig6.csv '$want'"

# --partial draws from the study as it is and runs nothing: the same CSV again; with no
# study there yet it exits 2 and names the directory
cp "$dir/fig8.csv" "$dir/fig8.before.csv"
"$exe" figure fig8 --quick --partial --out "$dir" > /dev/null 2>&1 && cmp -s "$dir/fig8.csv" "$dir/fig8.before.csv" \
  && ok "fig8 --partial redraws the finished study: the same CSV" || bad "fig8 --partial: CSV changed or failed"
# fig8 stands on its points' summaries (near_wall.last_tau): without their trajectories
# (a study kept without them, as the repository keeps its studies) the same CSV
mkdir -p "$dir/kept"
for t in "$dir"/fig8.quick.study/points/*/trajectory.csv; do mv "$t" "$dir/kept/$(basename "$(dirname "$t")").csv"; done
"$exe" figure fig8 --quick --partial --out "$dir" > /dev/null 2>&1 && cmp -s "$dir/fig8.csv" "$dir/fig8.before.csv" \
  && ok "fig8 without its points' trajectories: the same CSV (from summary.json)" || bad "fig8 without trajectories: CSV changed or failed"
for t in "$dir"/kept/*.csv; do mv "$t" "$dir/fig8.quick.study/points/$(basename "$t" .csv)/trajectory.csv"; done
# --redraw draws fig8 again from fig8.csv and fig8_free.csv alone (no study): the same
# CSV, a new PNG; a figure that keeps less than it draws refuses it (exit 2)
mv "$dir/fig8.quick.study" "$dir/fig8.quick.moved"
rm -f "$dir/fig8.png"
"$exe" figure fig8 --quick --redraw --out "$dir" > /dev/null 2>&1 && [ "$(png_size "$dir/fig8.png")" = 1200x500 ] &&
  cmp -s "$dir/fig8.csv" "$dir/fig8.before.csv" && ok "fig8 --redraw: drawn again from its CSV, no study" ||
  bad "fig8 --redraw failed"
mv "$dir/fig8.quick.moved" "$dir/fig8.quick.study"
out=$("$exe" figure fig3 --quick --redraw --out "$dir" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q -- "--redraw is for fig8 and fig9" && ok "fig3 --redraw: exit 2: $out" || bad "fig3 --redraw: exit $rc: $out"
# the free-space psi* curve is kept in fig8_free.csv and reused; a damaged one is swept again
head -c 40 "$dir/fig8_free.csv" > "$dir/fig8_free.broken" && cp "$dir/fig8_free.broken" "$dir/fig8_free.csv"
"$exe" figure fig8 --quick --partial --out "$dir" > /dev/null 2>&1 && cmp -s "$dir/fig8.csv" "$dir/fig8.before.csv" &&
  [ "$(wc -l < "$dir/fig8_free.csv")" -ge 3 ] && ok "a damaged fig8_free.csv is swept again: the same CSV" ||
  bad "fig8 with a damaged fig8_free.csv: $(head -3 "$dir/fig8_free.csv")"
mkdir "$dir/empty"
msg=$("$exe" figure fig9 --quick --partial --out "$dir/empty" 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "no study to draw from" <<< "$msg" && [ ! -e "$dir/empty/fig9.quick.study" ] \
  && ok "--partial without a study exits 2: $msg" || bad "--partial without a study: exit $rc, '$msg'"

# fig8-continued draws the outcome map's continued row of shape A (the same study, run
# once): its rows, in increasing k^H, are the map's rows of that row, verdict and end time
python3 - "$dir/fig8-continued.csv" "$dir/outcome-map.csv" <<'PY' && ok "fig8-continued: the map's continued row, sorted by k^H" || bad "fig8-continued: not the map's continued row"
import csv, sys
fig = list(csv.DictReader(open(sys.argv[1])))
row = {r["k_H"]: r for r in csv.DictReader(open(sys.argv[2])) if r["shape"] == "A" and r["start_h0"] == "continued"}
ks = [float(r["k_H"]) for r in fig]
assert len(fig) == len(row) >= 2 and ks == sorted(ks), (ks, list(row))
for r in fig:
    m = row[r["k_H"]]
    assert r["outcome"] == (m["outcome"] or m["state"]) and float(r["t_end"]) == float(m["t_end"]), (r, m)
PY

"$exe" figure fig99 --quick --out "$dir" > /dev/null 2>&1; rc=$?
[ $rc -eq 2 ] && ok "unknown figure exits 2" || bad "unknown figure exits $rc"
touch "$dir/afile"
"$exe" figure fig6 --quick --out "$dir/afile" > /dev/null 2>&1; rc=$?
[ $rc -eq 2 ] && ok "--out onto a file exits 2" || bad "--out onto a file exits $rc"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
