#!/usr/bin/env bash
# Prints, one per line and sorted, every identifier that cannot name a generated model's
# namespace for one compiler and mode: the macros and the global-scope names (functions,
# variables, types, struct tags, namespaces) of the C and C++ standard headers and of the
# runtime headers a generated header includes. A name collides when
#   inline namespace NAME {}
# fails to compile after those headers: a macro that does not expand to a fresh identifier, an
# entity of another kind, or an existing (non-inline) namespace such as std or Eigen.
# Keywords are refused by codegen on their own and are not probed (they derail the parser).
#   find_reserved_names.sh RUNTIME_INCLUDE_DIR EIGEN_INCLUDE_DIR CXX [FLAGS...]
set -euo pipefail
runtime_include=$1 eigen_include=$2
shift 2
cxx=("$@")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
here=$(cd "$(dirname "$0")" && pwd)
compile() { "${cxx[@]}" -I"$runtime_include" -isystem "$eigen_include" "$@"; }
no_error_limit=-fmax-errors=0
if "${cxx[0]}" --version | grep -q clang; then no_error_limit=-ferror-limit=0; fi

# Every standard header this compiler and library provide, then the runtime's. Bare-metal
# libraries lack some, and some combinations do not compile (picolibc's C complex macros
# break Eigen): then the headers are added one at a time, each kept only when everything so
# far still compiles with the runtime's.
headers=$(grep -v '^#' "$here/standard_headers.txt")
for header in evaluate integrate model_view stepper; do
  echo "#include \"bmds/runtime/$header.hpp\""
done > "$work/runtime.hpp"
for header in $headers; do echo "#include <$header>"; done > "$work/kept.hpp"
cat "$work/kept.hpp" "$work/runtime.hpp" > "$work/all.cpp"
if ! compile -fsyntax-only "$work/all.cpp" 2>/dev/null; then
  : > "$work/kept.hpp"
  for header in $headers; do
    { cat "$work/kept.hpp"; echo "#include <$header>"; cat "$work/runtime.hpp"; } > "$work/one.cpp"
    if compile -fsyntax-only "$work/one.cpp" 2>/dev/null; then
      echo "#include <$header>" >> "$work/kept.hpp"
    else
      echo "find_reserved_names: <$header> left out for ${cxx[*]}" >&2
    fi
  done
  cat "$work/kept.hpp" "$work/runtime.hpp" > "$work/all.cpp"
fi
compile -fsyntax-only "$work/all.cpp"

valid() { grep -E '^[A-Za-z][A-Za-z0-9_]{0,63}$' | grep -v '__' | sort -u; }
compile -dM -E "$work/all.cpp" | awk '{print $2}' | sed 's/(.*//' | valid > "$work/macros"
compile -E -P "$work/all.cpp" | grep -oE '\b[A-Za-z][A-Za-z0-9_]*\b' | valid > "$work/tokens"
grep -v '^#' "$here/keywords.txt" | tr ' ' '\n' | grep . | sort -u > "$work/keywords"
comm -23 "$work/tokens" "$work/macros" | comm -23 - "$work/keywords" > "$work/candidates"

# One probe per line; the lines with an error name the colliding candidates.
lines=$(wc -l < "$work/all.cpp")
cp "$work/all.cpp" "$work/probe.cpp"
sed 's/.*/inline namespace & {}/' "$work/candidates" >> "$work/probe.cpp"
compile -fsyntax-only "$no_error_limit" "$work/probe.cpp" 2> "$work/errors" || true
grep -oE "^$work/probe.cpp:[0-9]+:" "$work/errors" | sed -E 's/.*:([0-9]+):$/\1/' | sort -un |
  awk -v base="$lines" '{print $1 - base}' > "$work/bad_lines"
awk 'NR == FNR {bad[$1] = 1; next} (FNR in bad)' "$work/bad_lines" "$work/candidates" > "$work/collide"

# The rest must really be free: all of them as the header writes its namespace, no error.
comm -23 "$work/candidates" <(sort "$work/collide") |
  sed 's/.*/namespace & { inline constexpr int bmds_probe = 0; }/' > "$work/free.cpp"
cat "$work/all.cpp" "$work/free.cpp" > "$work/verify.cpp"
if ! compile -fsyntax-only "$work/verify.cpp" 2> "$work/verify_errors"; then
  echo "find_reserved_names: names thought free do not compile:" >&2
  head -40 "$work/verify_errors" >&2
  exit 1
fi
sort -u "$work/macros" "$work/collide"
