#!/usr/bin/env bash
# The install (README.md "Install"), as a user gets it: `cmake --install` of this build tree into
# a scratch prefix outside the checkout; examples/consumer configured against it with
# find_package(demcal), built and run (its own checks); and the installed bin/demcal
# run from a folder outside the checkout on its default data: from the install prefix, from
# DEMCAL_DATA_DIR, refused naming DEMCAL_DATA_DIR when that folder lacks the file, and a path
# given on the command line taken as given. Each check names what it found when it fails.
#
# Usage: install_test.sh BUILD_DIR SOURCE_DIR [CMAKE_ARGS...]  (the consumer's configure
# arguments: generator, compilers, flags; tests/CMakeLists.txt passes this build's).
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
shift 2
work=$(mktemp -d "${TMPDIR:-/tmp}/demcal_install_test.XXXXXX")
prefix="$work/prefix"
data="$prefix/share/demcal/data"
start=$SECONDS

say() { echo "install-test: $* ($((SECONDS - start)) s)"; }
fail() {
  echo "install-test: FAILED: $*" >&2
  echo "install-test: the scratch folder is left in $work" >&2
  exit 1
}
# expect FILE TEXT: FILE holds TEXT (fixed string).
expect() { grep -qF -- "$2" "$1" || { cat "$1" >&2; fail "$1 lacks: $2"; }; }

case "$work" in "$src"/*) fail "the scratch folder $work is inside the checkout $src" ;; esac

cmake --install "$build" --prefix "$prefix" >"$work/install.log" 2>&1 || { cat "$work/install.log" >&2; fail "cmake --install"; }
config=$(find "$prefix" -name demcalConfig.cmake -print -quit)
for f in "$prefix/bin/demcal" "$data/table1_samples.csv" "$data/table2_sliding_friction.csv" "$data/slope/slope_geometry_cheng2007.csv" \
         "$data/scenes/drop_2d.toml" "$data/verification/chung_ooi_2011.toml" "$prefix/include/demcal/core/simulation.h" \
         "$prefix/include/demcal/io/version.h" "$prefix/share/doc/demcal/README.md" "$prefix/share/doc/demcal/docs/engine.md" \
         "$config" "$(dirname "$config")/demcalConfigVersion.cmake" "$(dirname "$config")/demcalTargets.cmake"; do
  [[ -f "$f" ]] || fail "not installed: ${f#"$prefix"/}"
done
say "installed into $prefix"

# The consumer: find_package(demcal); slide on demcal::core (a closed form), lem on every target
# (the installed Table 2 and Bishop's factor of safety).
cmake -S "$src/examples/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" "$@" >"$work/consumer-configure.log" 2>&1 ||
  { cat "$work/consumer-configure.log" >&2; fail "configuring examples/consumer against the install"; }
cmake --build "$work/consumer" >"$work/consumer-build.log" 2>&1 || { cat "$work/consumer-build.log" >&2; fail "building examples/consumer"; }
say "examples/consumer configured and built"
for exe in slide lem; do
  "$work/consumer/$exe" >"$work/$exe.log" 2>&1 || { cat "$work/$exe.log" >&2; fail "examples/consumer's $exe"; }
  cat "$work/$exe.log"
  expect "$work/$exe.log" "within tolerance"
done

# The installed demcal, from a folder outside the checkout, with nothing pointing at the source tree.
unset DEMCAL_DATA_DIR
mkdir -p "$work/elsewhere"
cd "$work/elsewhere"
demcal="$prefix/bin/demcal"

"$demcal" lem --out lem >lem.log 2>&1 || { cat lem.log >&2; fail "demcal lem on the installed data"; }
expect lem.log "factor of safety"
expect lem/summary.json "\"outline\": \"$data/slope/slope_geometry_cheng2007.csv\""
expect lem/summary.json "\"found_by\": \"install prefix\""
# Bishop on Cheng's outline with the default soil: the published 1.401 (as Cli.LemPrintsTheFactorOfSafetyAndWritesTheCircle).
fs=$(sed -n 's/^  "factor_of_safety": \([0-9.eE+-]*\),*$/\1/p' lem/summary.json)
awk -v f="$fs" 'BEGIN { exit !(f != "" && f - 1.401 < 0.007 && 1.401 - f < 0.007) }' ||
  { cat lem/summary.json >&2; fail "lem: factor of safety '$fs', expected 1.401 +- 0.007"; }

"$demcal" tilt --upper S4 --lower S5 --draws 1 --threads 1 --quiet --out tilt >tilt.log 2>&1 || { cat tilt.log >&2; fail "demcal tilt on the installed data"; }
expect tilt/summary.json "\"size_classes\": \"$data/table1_samples.csv\""
expect tilt/summary.json "\"micro_friction\": \"$data/table2_sliding_friction.csv\""
expect tilt/summary.json "\"measured\": \"$data/table2_sliding_friction.csv\""
say "installed demcal: lem and tilt read the installed data"

# DEMCAL_DATA_DIR comes first, and a folder that lacks the file is refused (exit 2) naming it.
cp -r "$data" mydata
DEMCAL_DATA_DIR="$work/elsewhere/mydata" "$demcal" lem --out lem_env >lem_env.log 2>&1 || { cat lem_env.log >&2; fail "lem with DEMCAL_DATA_DIR"; }
expect lem_env/summary.json "\"outline\": \"$work/elsewhere/mydata/slope/slope_geometry_cheng2007.csv\""
expect lem_env/summary.json "\"found_by\": \"DEMCAL_DATA_DIR\""
mkdir empty
rc=0
DEMCAL_DATA_DIR="$work/elsewhere/empty" "$demcal" tilt --upper S4 --lower S5 --draws 1 --quiet --out tilt_empty >empty.log 2>&1 || rc=$?
[[ $rc -eq 2 ]] || { cat empty.log >&2; fail "tilt with DEMCAL_DATA_DIR on an empty folder: exit $rc, expected 2"; }
expect empty.log "--micro-friction: the default data file table2_sliding_friction.csv is not in $work/elsewhere/empty (DEMCAL_DATA_DIR)"
[[ ! -e tilt_empty ]] || fail "the refused tilt wrote tilt_empty"

# A path given on the command line is the user's, relative to the working folder.
cp "$data/slope/slope_geometry_cheng2007.csv" my_outline.csv
"$demcal" lem --outline my_outline.csv --out lem_mine >lem_mine.log 2>&1 || { cat lem_mine.log >&2; fail "lem --outline my_outline.csv"; }
expect lem_mine/summary.json '"outline": "my_outline.csv"'
say "DEMCAL_DATA_DIR and paths given on the command line"

cd /
rm -rf "$work"
say "passed"
