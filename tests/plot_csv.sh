#!/usr/bin/env bash
# `hookswim plot` on one CSV of each kind hookswim writes (issue 18): a run's
# trajectory.csv, a sweep's sweep.csv, a study's index.csv, the figures' data (the
# committed media/figures/*.csv, and fig1, fig3, fig4, fig5, fig10 and outcome-map's
# formats written here as src/figure/*.c writes them; figure_quick plots the real ones): exit 0, a PNG, the default axes, the series split by a key
# column or by t going back, equal scales for lengths, and bad input named by file, line
# and column, nothing written.  Usage: plot_csv.sh HOOKSWIM SOURCE_DIR
set -u
exe=$1
src=$2
export OPENBLAS_NUM_THREADS=1
. "$src/tests/lib.sh"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
is_png() { [ "$(head -c 8 "$1" 2>/dev/null | od -An -c | tr -d ' ')" = '211PNG\r\n032\n' ]; }
plots() { # name expected-text CSV [options]: exit 0, the text in the line printed, a PNG
    local name=$1 text=$2 csv=$3 out rc
    shift 3
    rm -f "${csv%.csv}.png"
    out=$("$exe" plot "$csv" "$@" 2>&1)
    rc=$?
    [ $rc -eq 0 ] && grep -qF -- "$text" <<<"$out" && is_png "${csv%.csv}.png" && ok "$name: $out" ||
        bad "$name: exit $rc, '$out' (expected '$text' and ${csv%.csv}.png)"
}
refuses() { # name expected-text CSV [options]: exit 2, the text on stderr, no PNG
    local name=$1 text=$2 csv=$3 err rc
    shift 3
    rm -f "${csv%.csv}.png"
    err=$("$exe" plot "$csv" "$@" 2>&1 >/dev/null)
    rc=$?
    [ $rc -eq 2 ] && grep -qF -- "$text" <<<"$err" && [ ! -e "${csv%.csv}.png" ] && ok "$name (exit 2: $err)" ||
        bad "$name: exit $rc, '$err' (expected exit 2, '$text', no PNG)"
}

# the figures' committed data: text columns (outcome), nan cells, a '#' comment line
for f in fig8 fig9; do # a series per outcome among the points with a height (the committed data grow)
    n=$(python3 -c "
import csv,math,sys
print(len({r['outcome'] for r in csv.DictReader(open(sys.argv[1])) if r['h_mean'] not in ('','nan') and math.isfinite(float(r['h_mean']))}))" \
        "$src/media/figures/$f.csv")
    cp "$src/media/figures/$f.csv" "$src/media/figures/${f}_free.csv" "$dir/"
    plots "$f.csv (text column outcome, nan cells)" "h_mean against k_H, $n series drawn" "$dir/$f.csv"
    plots "${f}_free.csv (a comment line first)" "psi_star against k_H, 1 series drawn" "$dir/${f}_free.csv"
done
# fig3.csv: three runs one after another (t starts again): three series, not one zig-zag
python3 -c "
import math
print('k_H,t,psi,psi_star')
for k in (0.5, 1, 2):
    for i in range(40): print('%g,%.10g,%.10g,%.10g' % (k, 0.05 * i, 0.1 * math.sin(0.05 * i * k), 0.13))" > "$dir/fig3.csv"
plots "fig3.csv: a series per run" "psi against t, 3 series drawn" "$dir/fig3.csv"
plots "fig3.csv --by none: the runs still part where t goes back" "3 series drawn" "$dir/fig3.csv" --by none
# fig5.csv: shapes A and B in a text column
python3 -c "
print('shape,k_H,psi_star,Lambda,U_star,U_R,U_star_over_U_R')
for s in 'AB':
    for i in range(6): print('%s,%.6g,%.10g,%.10g,-1.1,-1.3,0.85' % (s, 0.5 + 0.25 * i, 0.1 + 0.02 * i, -1 + 0.3 * i))" > "$dir/fig5.csv"
plots "fig5.csv: shapes A and B" "psi_star against k_H, 2 series drawn" "$dir/fig5.csv"
plots "fig5.csv --by none: one series" "psi_star against k_H, 1 series drawn" "$dir/fig5.csv" --by none
plots "fig5.csv --y Lambda,U_star" "Lambda,U_star against k_H, 4 series drawn" "$dir/fig5.csv" --y Lambda,U_star
# fig10.csv: the paths of x^B, one per panel, seen from above: equal scales
python3 -c "
import math
print('panel,k_H,t,x,y,z')
for p in range(4):
    for i in range(30): print('%d,%g,%.10g,%.10g,%.10g,0' % (p, 1 if p < 2 else 0.5, 0.1 * i, 3 * math.cos(0.2 * i), math.sin(0.2 * i)))" > "$dir/fig10.csv"
plots "fig10.csv --x x --y y: a series per panel, equal scales" "y against x, 4 series drawn, equal scales" \
    "$dir/fig10.csv" --x x --y y
# outcome-map.csv: shape and start (numbers and 'continued') and verdicts as keys
python3 -c "
print('shape,start_h0,k_H,state,outcome,t_end,h_mean,h_min,h_max,psi_min,psi_max,gap_min,orbit_radius,continued_from_k_H')
for s in 'AB':
    for h0 in ('1', '1.5', 'continued'):
        for k in (0.6, 1, 2): print('%s,%s,%g,done,%s,60,%g,nan,nan,nan,nan,nan,nan,' % (s, h0, k, 'collided' if k < 1 else 'undecided', 0.9 + 0.1 * k))" > "$dir/outcome-map.csv"
plots "outcome-map.csv: a series per shape, start and verdict" "h_mean against k_H, 12 series drawn, 18 rows" "$dir/outcome-map.csv"
plots "outcome-map.csv --by shape" "h_mean against k_H, 2 series drawn" "$dir/outcome-map.csv" --by shape
# fig1.csv and fig4.csv: nothing to plot, said
printf 'model,psi\nkirchhoff,0.13\nrigid,0\n' > "$dir/fig1.csv"
refuses "fig1.csv: nothing to plot against" "nothing to plot against psi by default; its columns of numbers: psi" "$dir/fig1.csv"
printf 'row,k_H,t_left,t_right\n' > "$dir/fig4.csv"
refuses "fig4.csv: no rows" "fig4.csv:1: no rows after the header" "$dir/fig4.csv"
# a run, a sweep, a study, as the commands write them (tiny)
"$exe" run --set mesh.nodes=100 --set time.duration=0.05 --out "$dir/run" 2>/dev/null
cp "$dir/run/trajectory.csv" "$dir/trajectory.csv"
n=$(rows "$dir/trajectory.csv")
plots "trajectory.csv: psi against t" "psi against t, 1 series drawn, $n rows" "$dir/trajectory.csv"
plots "trajectory.csv --x x --y y: equal scales" "y against x, 1 series drawn, equal scales" "$dir/trajectory.csv" --x x --y y
plots "trajectory.csv --x t --y x: not both lengths" "x against t, 1 series drawn, $n rows" "$dir/trajectory.csv" --x t --y x
out=$("$exe" plot "$dir/run" 2>&1) && is_png "$dir/run/plot.png" && ok "plot DIR: DIR/plot.png ($out)" || bad "plot DIR: $out"
"$exe" steady --set mesh.nodes=100 --sweep hook.stiffness=1:0.9:-0.05 --out "$dir/sweep" >/dev/null 2>&1
plots "sweep.csv: psi_star against the key swept" "psi_star against hook.stiffness, 1 series drawn, 3 rows" \
    "$dir/sweep/sweep.csv"
mkdir -p "$dir/study" && printf '[study]\nvary = hook.stiffness\nvalues = 1, 1.1\nset = mesh.nodes=100\nset = time.duration=0.01\n' > "$dir/study/study.ini"
"$exe" study "$dir/study" --jobs 1 >/dev/null 2>&1
plots "a study's index.csv: t_end against the key varied" "t_end against hook.stiffness, 1 series drawn, 2 rows" \
    "$dir/study/index.csv"
printf 'point,hook.stiffness,state,outcome,t_end,wall_seconds,from\n0,1,done,accumulating,5,10.5,\n1,0.9,done,collided,3.2,8,0\n2,1.1,running,,nan,1,0\n' > "$dir/index.csv"
plots "index.csv with verdicts: a series each" "t_end against hook.stiffness, 2 series drawn, 3 rows" "$dir/index.csv"

# bad input: the file, the line and the column named, nothing written
refuses "--y of a text column" "fig8.csv:2: column 2 ('outcome') holds text ('collided'), not numbers" "$dir/fig8.csv" --y outcome
refuses "--x of no column" "fig8.csv:1: no column 'kH' in the header; its columns of numbers: k_H, h_min" "$dir/fig8.csv" --x kH
printf 'a,b,c\n1,2,3\n4,5\n' > "$dir/short.csv"
refuses "a short row" "short.csv:3: 2 fields, the header (line 1) has 3" "$dir/short.csv"
printf 'name,kind\na,b\n' > "$dir/text.csv"
printf 'k_H,outcome,h_mean,t_end\n1,undecided,nan,0.05\n' > "$dir/quick8.csv"
plots "fig8 --quick's one row: h_mean nan, t_end drawn" "t_end against k_H, 1 series drawn" "$dir/quick8.csv"
refuses "--y of nan cells only" "quick8.csv: no row has numbers in both k_H and h_mean (their cells are empty or nan)" \
    "$dir/quick8.csv" --y h_mean
refuses "no column of numbers" "text.csv: no column of numbers to plot" "$dir/text.csv"
refuses "--by of no column" "no column 'shap' in the header; its columns: shape, k_H" "$dir/fig5.csv" --by shap
summary
