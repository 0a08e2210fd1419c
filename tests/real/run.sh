#!/usr/bin/env bash
# make test-real: Active Motion in a real Blender (Debian's 4.3 in a chroot, ../shared/tools/real-blender).
#
#   1. install   build the chroot if needed; `make dist`; install the linux-x64 zip with Blender's own
#                command line into a fresh user config (out/real/user); the extension is enabled and
#                `import mujoco` resolves to its bundled wheels
#   2. headless  `blender -b -c active_motion bake swing --seconds 10 ...` (the issue's command), then every
#                task `bake --help` lists, at its defaults; each result passes ../shared/acceptance/check.py
#                (trace and blend, with .venv, outside the chroot); bad input exits 2 and writes nothing
#   3. ui        on a virtual screen: tests/real/pilot.py drives Blender with xdotool, and
#                tests/real/driver.py (inside Blender) reports what Blender shows; screenshots in out/ui/
#
# Every check prints "ok" or "FAIL" with what it saw; a check that cannot run says so and fails. The last
# lines give each part's time. Exit status 1 when anything failed.
# Needs root (the tool chroots and bind-mounts) and, the first time, Debian's package servers.
set -uo pipefail
cd "$(dirname "$0")/../.."

RB=${REAL_BLENDER:-$(cd .. && pwd)/shared/tools/real-blender}
CHECK=${ACCEPTANCE_CHECK:-$(cd .. && pwd)/shared/acceptance/check.py}
PY=.venv/bin/python
OUT=out/real                 # logs, traces, scenes, JSON; /work/$OUT inside the chroot
SHOTS=out/ui                 # the screenshots
USER_DIR=$OUT/user           # the fresh Blender user config the zip is installed into
T0=$(date +%s.%N)
FAILED=()
TIMES=()

ok() { echo "ok   $1: $2"; }
fail() { echo "FAIL $1: $2"; FAILED+=("$1"); }
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
part_done() { TIMES+=("$(printf '%-9s %6s s  %s' "$1" "$(since "$2")" "${3:-}")"); }
tail_of() { tail -n "${2:-12}" "$1" | sed 's/^/       /'; }
in_blender() { "$RB" sh bash tests/real/with_user.sh "/work/$USER_DIR" "$@"; }  # a command in the chroot

summary() {
  echo
  echo "== test-real: time per part"
  printf '   %s\n' "${TIMES[@]}"
  echo "   total     $(since "$T0") s"
  if ((${#FAILED[@]})); then
    echo "== test-real FAILED: ${#FAILED[@]} check(s): ${FAILED[*]}"
    exit 1
  fi
  echo "== test-real passed"
  exit 0
}

not_run() {  # the parts that cannot run after $1 failed, each named as failed
  local why=$1; shift
  for p in "$@"; do fail "$p" "not run: $why"; done
}

# real-blender bind-mounts this checkout, /dev and /proc into its chroot for each command and unmounts
# them when the command ends; an unmount that finds them busy (a window's processes still closing) is
# skipped silently by the tool, and such leftovers pile up and can point at a checkout that is gone.
# So this run starts and ends with none left (lazily unmounted: one run at a time uses the chroot).
CHROOT=${REAL_BLENDER_ROOT:-${XDG_CACHE_HOME:-$HOME/.cache}/real-blender/trixie}
unmount_leftovers() {
  local p n
  for p in work dev proc; do
    n=0
    while mountpoint -q "$CHROOT/$p" 2>/dev/null && ((n < 100)); do
      umount -l "$CHROOT/$p" 2>/dev/null || break
      n=$((n + 1))
    done
    ((n)) && echo "     (unmounted $n leftover mount(s) on $CHROOT/$p)"
  done
  return 0
}
unmount_leftovers
trap unmount_leftovers EXIT

rm -rf "$OUT" "$SHOTS"
mkdir -p "$OUT" "$SHOTS"

# ------------------------------------------------------------------ 1. install as a user does
echo "== 1. install"
t=$(now)
if [[ ! -x $RB ]]; then
  fail chroot "the real-Blender tool is missing: $RB (set REAL_BLENDER to its path)"
  part_done chroot "$t" "no tool"; not_run "no real Blender" dist install headless ui; summary
fi
if [[ $(id -u) != 0 ]]; then
  fail chroot "needs root: real-blender builds the chroot with debootstrap, then chroots and bind-mounts"
  part_done chroot "$t" "not root"; not_run "no real Blender" dist install headless ui; summary
fi
if "$RB" setup >"$OUT/setup.log" 2>&1; then
  built=$(grep -q "Blender" "$OUT/setup.log" && echo "built now" || echo "already built")
  ok chroot "$(tail -n1 "$OUT/setup.log") ($built)"
  part_done chroot "$t" "$built"
else
  fail chroot "the chroot could not be built (it needs root and Debian's packages, deb.debian.org); $OUT/setup.log ends:"
  tail_of "$OUT/setup.log"
  part_done chroot "$t" "failed"; not_run "no real Blender" dist install headless ui; summary
fi

t=$(now)
version=$(sed -n 's/^version *= *"\(.*\)"/\1/p' blender_manifest.toml)
ZIP=dist/active_motion-$version-linux-x64.zip
rm -f "$ZIP"
if make dist >"$OUT/dist.log" 2>&1 && [[ -f $ZIP ]]; then
  ok dist "$ZIP ($(du -h "$ZIP" | cut -f1)): $(grep -o 'linux-x64.zip ([^)]*): .*' "$OUT/dist.log" | head -1)"
else
  fail dist "make dist did not build $ZIP; $OUT/dist.log ends:"
  tail_of "$OUT/dist.log"
fi
part_done dist "$t"

t=$(now)
rm -rf "$USER_DIR"
mkdir -p "$USER_DIR"
if [[ ! -f $ZIP ]]; then
  not_run "no zip" install
elif in_blender blender -b --command extension install-file -r user_default -e "/work/$ZIP" \
    >"$OUT/install.log" 2>&1; then
  ok install "blender -b --command extension install-file -r user_default -e $ZIP: $(grep -m1 STATUS "$OUT/install.log")"
  if in_blender blender -b --python tests/real/probe.py -- "/work/$OUT/probe.json" >"$OUT/probe.log" 2>&1 \
      && [[ -f $OUT/probe.json ]]; then
    "$PY" tests/real/check_install.py "$OUT/probe.json" "/work/$USER_DIR" || FAILED+=(install/checks)
  else
    fail install/probe "Blender could not report on the install; $OUT/probe.log ends:"
    tail_of "$OUT/probe.log"
  fi
else
  fail install "Blender's extension install-file failed; $OUT/install.log ends:"
  tail_of "$OUT/install.log"
fi
part_done install "$t"

# ------------------------------------------------------------------ 2. headless: blender -b -c active_motion
echo "== 2. headless"
t=$(now)
bake() {  # bake NAME ARGS...: blender -b -c active_motion bake ARGS..., log in $OUT/NAME.log
  local name=$1; shift
  in_blender blender -b -c active_motion bake "$@" >"$OUT/$name.log" 2>&1
}
# checks known to fail while their issue is open: reported on every run as KNOWN (with the issue), never
# hidden; one that starts to pass is reported too, so it can leave this list
declare -A KNOWN_OPEN=()
judge() {  # judge NAME TASK: check.py trace and blend on $OUT/NAME.npz and .blend
  local name=$1 task=$2 verb
  for verb in trace blend; do
    local args=(trace "$task" "$OUT/$name.npz")
    [[ $verb == blend ]] && args=(blend "$OUT/$name.npz" "$OUT/$name.blend")
    local known=${KNOWN_OPEN[$name/check-$verb]:-}
    if "$PY" "$CHECK" "${args[@]}" >"$OUT/$name.check-$verb.log" 2>&1; then
      ok "headless/$name/check-$verb" "$(grep -c '^ok' "$OUT/$name.check-$verb.log") checks hold"
      [[ -n $known ]] && echo "NOTE headless/$name/check-$verb now passes: take it off KNOWN_OPEN"
    elif [[ -n $known ]]; then
      echo "KNOWN headless/$name/check-$verb fails, as expected while $known:"
      grep -E '^FAIL' "$OUT/$name.check-$verb.log" | head -4 | sed 's/^/       /'
    else
      fail "headless/$name/check-$verb" "check.py ${args[*]}:"
      grep -E '^FAIL|Error|error' "$OUT/$name.check-$verb.log" | head -8 | sed 's/^/       /'
    fi
  done
}
run_bake() {  # run_bake NAME TASK ARGS...: bake, then judge
  local name=$1 task=$2; shift 2
  local s; s=$(now)
  if bake "$name" "$task" "$@" --out "/work/$OUT/$name.blend" --trace "/work/$OUT/$name.npz" \
      && [[ -f $OUT/$name.blend && -f $OUT/$name.npz ]]; then
    ok "headless/$name" "blender -b -c active_motion bake $task $* ($(since "$s") s): $(grep '^done:' "$OUT/$name.log")"
    judge "$name" "$task"
  else
    fail "headless/$name" "blender -b -c active_motion bake $task $* failed; $OUT/$name.log ends:"
    grep -v '^simulating:' "$OUT/$name.log" | tail -n 12 | sed 's/^/       /'
  fi
}

if in_blender blender -b -c active_motion --help >"$OUT/cli-help.log" 2>&1; then
  ok headless/cli "blender -b -c active_motion is registered: $(grep -m1 -o 'usage: .*' "$OUT/cli-help.log")"
else
  fail headless/cli "blender -b -c active_motion --help failed; $OUT/cli-help.log ends:"
  tail_of "$OUT/cli-help.log"
fi

# the issue's command, as written
run_bake swing swing --seconds 10

# every task the command line offers, at its own defaults (the checks judge each task's default clip)
in_blender blender -b -c active_motion bake --help >"$OUT/bake-help.log" 2>&1
mapfile -t TASKS < <("$PY" - "$OUT/bake-help.log" <<'EOF'
import re, sys
text = open(sys.argv[1]).read()
block = text.split("TASK", 2)[-1].split("options:")[0]   # the lines after "positional arguments: TASK"
print("\n".join(re.findall(r"^ {4}(\w+)\s", block, re.M)))
EOF
)
if ((${#TASKS[@]})); then
  ok headless/tasks "bake --help lists: ${TASKS[*]}"
  for task in "${TASKS[@]}"; do
    run_bake "$task-default" "$task"
  done
else
  fail headless/tasks "no task found in 'blender -b -c active_motion bake --help'; $OUT/bake-help.log ends:"
  tail_of "$OUT/bake-help.log"
fi

# bad input: exit 2, an error line naming the option, nothing written
bad=0
while IFS='|' read -r label option args; do
  bad=$((bad + 1))
  dir=$OUT/bad-$bad               # an empty folder: whatever appears in it was written by the bad bake
  mkdir -p "$dir"
  # shellcheck disable=SC2086  # $args is a list of words
  in_blender blender -b -c active_motion bake $args --out "/work/$dir/scene.blend" --trace "/work/$dir/trace.npz" \
    >"$OUT/bad-$bad.log" 2>&1
  rc=$?
  written=$(ls -A "$dir" | tr '\n' ' ')
  line=$(grep -m1 'error:' "$OUT/bad-$bad.log")
  if [[ $rc == 2 && -z $written && $line == *"$option"* ]]; then
    ok "headless/bad-input/$label" "bake $args: exit 2, nothing written: ${line#*error: }"
  else
    fail "headless/bad-input/$label" "bake $args: exit $rc (want 2), written: [${written}], error line: ${line:-none}"
  fi
done <<'EOF'
schedule jump:10|--schedule|swing --seconds 10 --schedule jump:10
negative seconds|--seconds|swing --seconds -5
start angle 95|--start-angle|swing --seconds 10 --start-angle 95
unknown task|jump|jump --seconds 10
EOF
part_done headless "$t"

# ------------------------------------------------------------------ 3. on screen
echo "== 3. ui"
t=$(now)
if [[ -f $USER_DIR/extensions/user_default/active_motion/blender_manifest.toml ]]; then
  if "$RB" x11 python3 tests/real/pilot.py --user "/work/$USER_DIR" --out "/work/$OUT/ui" --shots "/work/$SHOTS" \
      >"$OUT/ui.log" 2>&1; then
    cat "$OUT/ui.log"
  else
    cat "$OUT/ui.log"
    grep -q '^FAIL' "$OUT/ui.log" || fail ui "the pilot stopped without a verdict; $OUT/ui.log above"
    while read -r step; do FAILED+=("$step"); done < <(sed -n 's/^FAIL \(ui\/[^ ]*\).*/\1/p' "$OUT/ui.log")
  fi
  shots=$(cd "$SHOTS" && ls ./*.png 2>/dev/null | sed 's|^\./||' | tr '\n' ' ')
  echo "     screenshots in $SHOTS/: ${shots:-none}"
else
  not_run "the extension is not installed in $USER_DIR" ui
fi
part_done ui "$t"

summary
