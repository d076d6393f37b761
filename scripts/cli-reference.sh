#!/usr/bin/env bash
# Writes the command reference (docs/cli.md) from the executable's own --help, so that the two
# cannot drift: `make cli-doc` regenerates it, the test depvr.docs.CliReferenceMatchesHelp fails
# when it is out of date.
# Usage: scripts/cli-reference.sh DEPVR > docs/cli.md
set -euo pipefail
depvr=${1:?usage: cli-reference.sh DEPVR}
commands=(render pick bench slices register simulate-pet info phantom figures colormap-metrics cohort)
cat <<'TXT'
# depvr command reference

Generated from `depvr COMMAND --help` by `scripts/cli-reference.sh` (`make cli-doc`); a test fails
when this page and the executable disagree. Conventions (units, coordinates, views, defaults from
the data), the exit statuses and the error line are in [conventions.md](conventions.md).

Every option can also be given in a `--scene FILE.json` (long option names as keys; the command
line overrides the scene). Lengths are in mm, angles in degrees, coordinates LPS mm, opacities per
mm of ray path, transfer-function values `v` in the volume's own units.

TXT
for c in "${commands[@]}"; do printf -- '- [`depvr %s`](#depvr-%s)\n' "$c" "$c"; done
for c in "${commands[@]}"; do
  printf '\n## depvr %s\n\n```\n' "$c"
  "$depvr" "$c" --help
  printf '```\n'
done
