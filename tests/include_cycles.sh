#!/bin/sh
# The include graph has no cycle among the modules of src/, nor among those of ui/ (issue 14): a
# module is a name's .c/.cc and .h; module A depends on B when a file of A includes "B.h" from the
# same folder.  tsort(1) finds the cycles; each is printed.
#   tests/include_cycles.sh [DIR...]      (default: src ui)
#   tests/include_cycles.sh --self-test   the check itself: it finds planted cycles, passes a DAG
set -u
if [ "${1:-}" = --self-test ]; then
    t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
    mkdir "$t/dag" "$t/two" "$t/three"
    printf '#include "b.h"\n' > "$t/dag/a.c"; printf '#include <stdio.h>\n' > "$t/dag/b.h"; : > "$t/dag/b.c"
    printf '#include "b.h"\n' > "$t/two/a.c"; : > "$t/two/a.h"; printf '#include "a.h"\n' > "$t/two/b.c"; : > "$t/two/b.h"
    printf '#include "b.h"\n' > "$t/three/a.h"; printf '  #  include "c.h" // x\n' > "$t/three/b.c"; : > "$t/three/b.h"
    printf '#include "a.h"\n' > "$t/three/c.c"; : > "$t/three/c.h"
    ok=1
    "$0" "$t/dag" > /dev/null || { echo "include FAIL  self-test: a graph with no cycle was refused"; ok=0; }
    for d in two three; do
        if "$0" "$t/$d" > /dev/null; then echo "include FAIL  self-test: the planted $d-module cycle was not found"; ok=0; fi
    done
    [ $ok = 1 ] && echo "include ok    self-test: planted cycles of two and three modules found, a DAG passes"
    [ $ok = 1 ]; exit
fi
fail=0; n=0
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
dirs=${*:-src ui}
for d in $dirs; do
    edges="$scratch/$(echo "$d" | tr / _)"
    : > "$edges"
    for f in "$d"/*.c "$d"/*.cc "$d"/*.h; do
        [ -e "$f" ] || continue
        m=$(basename "$f"); m=${m%.*}
        echo "$m $m" >> "$edges" # every module is a node, with or without edges
        sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"/]*\)\.h".*/\1/p' "$f" | while read -r h; do
            [ "$h" != "$m" ] && [ -e "$d/$h.h" ] && echo "$m $h"
        done >> "$edges"
    done
    n=$((n + 1))
    if ! loops=$(tsort "$edges" 2>&1 >/dev/null) || [ -n "$loops" ]; then
        echo "include FAIL  $d: the include graph has a cycle:"
        printf '%s\n' "$loops" | sed -n 's/^tsort: \([^ :]*\)$/    \1/p; s/^tsort: .*input contains a loop:$/  a cycle:/p'
        fail=1
    fi
done
[ $fail = 0 ] && echo "include ok    no cycle among the modules of $dirs"
exit $fail
