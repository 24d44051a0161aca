#!/usr/bin/env bash
# The integer-only library (d6fix.c, the generated d6fix_tables.c, d6fix.h, d6fix_tables.h)
# must not mention float or double outside comments; only the host bridge
# d6fix_params.{c,h} may. Comments are removed by the C preprocessor.
set -uo pipefail
dir=${1:?usage: test_d6fix_nofloat.sh common/d6fix GENERATED_TABLES_C}
tables=${2:?usage: test_d6fix_nofloat.sh common/d6fix GENERATED_TABLES_C}
fail=0
for f in "$dir/d6fix.c" "$tables" "$dir/d6fix.h" "$dir/d6fix_tables.h"; do
  hits=$(gcc -fpreprocessed -dD -E -P -x c "$f" 2>/dev/null |
         grep -nE '\b(float|double|long double)\b|[0-9]\.[0-9]*([eE][-+]?[0-9]+)?[fFlL]?\b|\b[0-9]+[eE][-+]?[0-9]+\b' || true)
  if [ -n "$hits" ]; then echo "FAIL $f uses floating point:"; echo "$hits"; fail=1
  else echo "ok   $f: integer only"; fi
done
exit $fail
