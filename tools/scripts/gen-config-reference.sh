#!/usr/bin/env bash
# Regenerates core/config/REFERENCE.md from the schema (the readers' own key declarations).
set -euo pipefail
cd "$(dirname "$0")/../.."
VF2CTL=${VF2CTL:-build/default/tools/vf2ctl/vf2ctl}
{
  cat <<'HEAD'
# Configuration reference

Every key of the vf2 configuration (TOML), generated from the section readers themselves by
`vf2ctl schema` (`tools/scripts/gen-config-reference.sh`), so it cannot drift from the code: a test
fails when this file and the schema disagree. Units: SI unless the key's name or the unit column
says otherwise; `[]` marks an array of tables (`[[robot.frames]]`).

<!-- generated -->
HEAD
  "$VF2CTL" schema
} > core/config/REFERENCE.md
