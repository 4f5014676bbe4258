#!/bin/sh
# Runs each unit-test binary; prints one line per binary and fails if any failed.
build="$1"; shift
fail=0
for t in "$@"; do
    if out=$("$t" 2>&1); then
        skipped=$(printf '%s\n' "$out" | grep '^\[  SKIPPED \] test' | sort -u | wc -l)
        echo "unit  ok    $(basename "$t")  $(printf '%s\n' "$out" | grep -c '^\[       OK \]') tests$( [ "$skipped" -gt 0 ] && echo ", $skipped SKIPPED (a claim not met yet: see its message)")"
        [ "$skipped" -gt 0 ] && printf '%s\n' "$out" | grep -B3 '^\[  SKIPPED \]' | grep -v '^\[' | grep -v '^--' | sed 's/^/      /' 
    else
        printf '%s\n' "$out"
        echo "unit  FAIL  $(basename "$t")"
        fail=1
    fi
done
exit $fail
