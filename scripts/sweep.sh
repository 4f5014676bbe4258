#!/bin/sh
# sweep.sh: one headless run of a macro per point of a parameter grid, on every core, and one CSV
# table of the results.
#
#   scripts/sweep.sh [-j JOBS] [-o OUT.csv] [-b BIN] MACRO AXIS [AXIS...]
#
# AXIS is NAME=V1,V2,...  or  NAME=FROM:TO:STEP  (STEP > 0; TO included within STEP/1e6); several
# names joined by '+' take the same value (p_supply+p_suction=6000:14000:2000).  Each point runs
#   BIN --set NAME=VALUE ... --headless MACRO
# (`--set` is applied before the macro's first line, and `reset all` returns to it).  The macro
# reports its results on stdout as a line `result KEY=VALUE [KEY=VALUE...]` (an `echo` with
# expressions: `echo result height={max(y) - R}`); the last such line of a run is its row.
#
# The table: a header of the axes' first names, the result keys (as the first run that printed
# them), then `status` (the run's exit status: 0 ok, 1 an expect failed, 2 bad input); one row per
# point in grid order (the last axis fastest).  A run that printed no result line has empty result
# fields.  Exit status: 0 when every run exited 0, 1 when some run did not (the table is written
# either way), 2 for bad usage or a table that cannot be written.
set -eu

usage() {
    sed -n '2,18s/^# \{0,1\}//p' "$0" >&2
    exit 2
}

jobs=$(nproc 2>/dev/null || echo 2)
out=-
bin=build/rollroller
while getopts j:o:b:h opt; do
    case $opt in
        j) jobs=$OPTARG ;;
        o) out=$OPTARG ;;
        b) bin=$OPTARG ;;
        *) usage ;;
    esac
done
shift $((OPTIND - 1))
[ $# -ge 2 ] || usage
macro=$1; shift
case $jobs in '' | *[!0-9]* | 0) echo "sweep: -j JOBS: a whole number from 1" >&2; exit 2 ;; esac
[ -r "$macro" ] || { echo "sweep: $macro: cannot read the macro" >&2; exit 2; }
[ -x "$bin" ] || { echo "sweep: $bin: not built (make)" >&2; exit 2; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM

# The grid: one line per point, "INDEX<TAB>NAME=VALUE NAME=VALUE ...", the last axis fastest.
printf '%s\n' "$@" | awk -v tmp="$tmp" '
function die(msg) { print "sweep: " msg > "/dev/stderr"; bad = 1; exit 2 }
{
    eq = index($0, "=")
    if (eq < 2 || eq == length($0)) die("axis \"" $0 "\": expected NAME=V1,V2,... or NAME=FROM:TO:STEP")
    names[NR] = substr($0, 1, eq - 1); spec = substr($0, eq + 1)
    if (names[NR] !~ /^[A-Za-z_][A-Za-z0-9_]*(\+[A-Za-z_][A-Za-z0-9_]*)*$/) die("axis \"" $0 "\": bad name")
    if (split(spec, r, ":") == 3) {
        from = r[1] + 0; to = r[2] + 0; step = r[3] + 0
        if (step <= 0) die("axis \"" $0 "\": STEP must be above 0")
        n = 0
        for (k = 0; from + k * step <= to + step * 1e-6 && n < 100000; k++)
            vals[NR, ++n] = sprintf("%.10g", from + k * step)
    } else {
        n = split(spec, v, ",")
        for (k = 1; k <= n; k++) vals[NR, k] = v[k]
    }
    if (n == 0) die("axis \"" $0 "\": no values")
    for (k = 1; k <= n; k++) if (vals[NR, k] !~ /^[-+0-9.eE]+$|^[a-z0-9]+$/) die("axis \"" $0 "\": bad value \"" vals[NR, k] "\"")
    count[NR] = n; naxes = NR
}
END {
    if (bad) exit 2
    total = 1
    for (a = 1; a <= naxes; a++) total *= count[a]
    if (total > 100000) die("more than 100000 points")
    header = ""
    for (a = 1; a <= naxes; a++) { split(names[a], nm, "+"); header = header (a > 1 ? "," : "") nm[1] }
    print header > (tmp "/axes")
    for (p = 0; p < total; p++) {
        rest = p; line = ""; row = ""
        for (a = naxes; a >= 1; a--) {
            k = rest % count[a] + 1; rest = int(rest / count[a])
            m = split(names[a], nm, "+")
            for (j = 1; j <= m; j++) line = nm[j] "=" vals[a, k] " " line
            row = vals[a, k] (a < naxes ? "," : "") row
        }
        printf "%d\t%s\n", p, line > (tmp "/grid")
        print row > (tmp "/row." p); close(tmp "/row." p)
    }
}' || exit 2

# One run per point, JOBS at a time.  The worker gets "INDEX<TAB>NAME=VALUE ..." as one argument.
export SWEEP_BIN="$bin" SWEEP_MACRO="$macro" SWEEP_TMP="$tmp"
tr '\n' '\0' < "$tmp/grid" | xargs -0 -P "$jobs" -n 1 sh -c '
    idx=${1%%	*}; sets=${1#*	}; args=""
    for s in $sets; do args="$args --set $s"; done
    # shellcheck disable=SC2086
    "$SWEEP_BIN" $args --headless "$SWEEP_MACRO" >"$SWEEP_TMP/out.$idx" 2>"$SWEEP_TMP/err.$idx"
    echo $? >"$SWEEP_TMP/rc.$idx"' sh

# The table.
n=$(wc -l < "$tmp/grid")
awk -v tmp="$tmp" -v n="$n" '
BEGIN {
    getline axes < (tmp "/axes")
    nkeys = 0; failed = 0
    for (p = 0; p < n; p++) {
        res = ""
        while ((getline l < (tmp "/out." p)) > 0) if (l ~ /^result /) res = substr(l, 8)
        close(tmp "/out." p)
        line[p] = res
        m = split(res, kv, " ")
        for (j = 1; j <= m; j++) {
            e = index(kv[j], "="); if (e < 2) continue
            key = substr(kv[j], 1, e - 1)
            if (!(key in known)) { known[key] = 1; keys[++nkeys] = key }
        }
        getline rc[p] < (tmp "/rc." p); close(tmp "/rc." p)
        if (rc[p] != 0) {
            failed++
            if ((getline l < (tmp "/err." p)) > 0) print "sweep: point " p + 1 ": exit " rc[p] ": " l > "/dev/stderr"
        }
    }
    hdr = axes
    for (k = 1; k <= nkeys; k++) hdr = hdr "," keys[k]
    print hdr ",status"
    for (p = 0; p < n; p++) {
        getline row < (tmp "/row." p); close(tmp "/row." p)
        delete val
        m = split(line[p], kv, " ")
        for (j = 1; j <= m; j++) { e = index(kv[j], "="); if (e >= 2) val[substr(kv[j], 1, e - 1)] = substr(kv[j], e + 1) }
        for (k = 1; k <= nkeys; k++) row = row "," (keys[k] in val ? val[keys[k]] : "")
        print row "," rc[p]
    }
    if (failed) { print "sweep: " failed " of " n " runs did not exit 0" > "/dev/stderr"; exit 1 }
}' > "$tmp/table.csv" && st=0 || st=$?
# a table that cannot be written (disk full, no such folder) is no result: exit 2, not 1
if [ "$out" = - ]; then
    cat "$tmp/table.csv" 2>/dev/null || {
        rc=$?; [ $rc -gt 128 ] && exit $rc # the reader went away (| head): as any filter
        echo "sweep: cannot write the table to standard output" >&2; exit 2; }
else
    cp "$tmp/table.csv" "$out" 2>"$tmp/cp.err" || { echo "sweep: cannot write the table: $(cat "$tmp/cp.err")" >&2; exit 2; }
fi
exit $st
