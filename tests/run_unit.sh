#!/bin/sh
# Runs each unit-test binary; prints one line per binary and fails if any failed.
build="$1"; shift
fail=0
for t in "$@"; do
    if out=$("$t" 2>&1); then
        echo "unit  ok    $(basename "$t")  $(printf '%s\n' "$out" | grep -c '^\[       OK \]') tests"
    else
        printf '%s\n' "$out"
        echo "unit  FAIL  $(basename "$t")"
        fail=1
    fi
done
exit $fail
