#!/usr/bin/env bash
# Real neuroimaging data from Debian's mricron-data package (installed if missing, through the
# project's one package list): the brain-extracted T1 template ch2bet.nii.gz (181x217x181, 1 mm)
# and the AAL atlas aal.nii.gz on the same grid (labels numbered as in aal.nii.txt).
# Usage: Data/mricron-data.sh    prints the directory holding them.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
templates=/usr/share/mricron/templates
if [ ! -f "$templates/ch2bet.nii.gz" ] || [ ! -f "$templates/aal.nii.gz" ]; then
  bash "$here/../scripts/install-deps.sh"
fi
for f in ch2bet.nii.gz aal.nii.gz aal.nii.txt; do
  [ -f "$templates/$f" ] || { echo "mricron-data.sh: $templates/$f missing after installing mricron-data" >&2; exit 1; }
done
echo "$templates"
