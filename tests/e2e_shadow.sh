# Sourced by tests/e2e.sh: the shadow model beside the arm rig, and --set in the dashboard.
S_main=$S; S=shadow
START_ARGS="--set zeta=0 --set mc=1.5" start "$S" 100 30
if wait_for "$S" 'numbers' 10; then
    typeline 'echo SET zeta={zeta} mc={mc}'
    if wait_for "$S" 'SET zeta=0 mc=1.5' 3; then pass "--set reaches the dashboard"
    else fail "--set reaches the dashboard" "$(screen "$S")"; fi
    typeline 'reset all'
    typeline 'echo AFTER zeta={zeta} mc={mc}'
    if wait_for "$S" 'AFTER zeta=0 mc=1.5' 3; then pass "--set: reset all returns to it"
    else fail "--set: reset all returns to it" "$(screen "$S")"; fi
    typeline 'model arm'
    typeline 'shadow analytic'
    typeline 'torque 1 for 1'
    # the gap rows appear, and on the Fig 4.4-like drive the gap stays tiny while theta grows
    if wait_num theta_gap 'v > -0.01 && v < 0.01' 3 && wait_num x 'v < -0.3' 8 && wait_num theta_gap 'v > -0.01 && v < 0.01' 1
    then pass "shadow analytic beside arm: the gap shows and stays small"
    else fail "shadow analytic beside arm: the gap shows and stays small" "$(screen "$S")"; fi
    typeline 'shadow off'
    if wait_gone "$S" 'theta_gap' 3; then pass "shadow off: the gap rows go"
    else fail "shadow off: the gap rows go" "$(screen "$S")"; fi
else fail "shadow: the dashboard did not open" "$(screen "$S")"; fi
tm kill-session -t "$S" 2>/dev/null
S=$S_main

# A play whose statement budget (64 between looks at the clock) runs out right after `pause on`
# still ends: the yield needs no clock (it stalled until p before: e2e plays of fig4_19 and fig4_20
# hung when their count fell there)
S_main=$S; S=yieldpause
start "$S" 100 30
if wait_for "$S" 'numbers' 10; then
    { for i in $(seq 1 62); do echo "set zeta 0.8"; done; echo "pause on"; echo "echo AFTER PAUSE"; } > "$T/yield62.rr"
    typeline "play $T/yield62.rr"
    if wait_for "$S" 'AFTER PAUSE' 3 && wait_for "$S" 'yield62.rr: done' 2; then pass "play: a statement yield right after pause on goes on"
    else fail "play: a statement yield right after pause on goes on" "$(screen "$S")"; fi
else fail "play yield: the dashboard did not open" "$(screen "$S")"; fi
tm kill-session -t "$S" 2>/dev/null
S=$S_main
