#!/usr/bin/env bash
# Regenerates the generated references (between their BEGIN/END markers) from the option
# declarations:
#   docs/configs.md     "options reference": `vantage options --markdown`
#   docs/simulation.md  "world reference":   `vantage options --markdown --world`
# The ctests options_reference_is_current and world_reference_is_current fail until this has
# been run after a declaration changed.
#   scripts/update_options_reference.sh [path/to/vantage]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/release/experiments/vantage}

# update <doc> <marker> <vantage options arguments...>
update() {
  local doc=$1 marker=$2
  shift 2
  local generated
  generated=$("$bin" options "$@"; echo x)  # x keeps the trailing newline
  generated=${generated%x}
  python3 - "$doc" "$marker" "$generated" <<'PY'
import sys
path, marker, generated = sys.argv[1], sys.argv[2], sys.argv[3]
text = open(path, encoding="utf-8").read()
begin, end = "<!-- BEGIN %s -->\n" % marker, "<!-- END %s -->" % marker
i, j = text.index(begin) + len(begin), text.index(end)
open(path, "w", encoding="utf-8").write(text[:i] + generated + text[j:])
PY
  echo "updated $doc ($marker)"
}

update docs/configs.md "options reference" --markdown
update docs/simulation.md "world reference" --markdown --world
