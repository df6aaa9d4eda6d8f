# lib.sh - what the end-to-end test scripts share (sourced): PASS/FAIL lines and their
# count, a summary.json field, the rows of a trajectory and waiting for them.
pass=0
fail=0
ok() { echo "PASS: $*"; pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fail=$((fail + 1)); }
# field FILE KEY: a top-level value of a JSON file ("" when absent or unreadable)
field() { python3 -c "import json,sys;print(json.load(open(sys.argv[1])).get(sys.argv[2], ''))" "$1" "$2" 2>/dev/null; }
# rows_ok CSV: the number of rows when every row has the header's number of fields, else nothing
rows_ok() {
    python3 -c "
import sys
L=open(sys.argv[1]).read().split('\n')
assert L[-1]=='' and len(L)>2
n=len(L[0].split(','))
assert all(len(r.split(','))==n for r in L[1:-1])
print(len(L)-2)" "$1" 2>/dev/null
}
# rows CSV: its rows below the header (0 when there is no file)
rows() { [ -f "$1" ] && echo $(($(wc -l < "$1") - 1)) || echo 0; }
# wait_rows PID CSV N [SECONDS]: until the running PID has written N rows (at most SECONDS, 300)
wait_rows() {
    for _ in $(seq 1 $((${4:-300} * 5))); do
        kill -0 "$1" 2>/dev/null || return
        [ "$(rows "$2")" -ge "$3" ] && return
        sleep 0.2
    done
}
# summary: the count, and the exit status of the script
summary() { echo "$pass passed, $fail failed"; [ "$fail" -eq 0 ]; }
