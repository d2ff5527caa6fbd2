#!/usr/bin/env bash
# What APIC costs against FLIP: setting.sh over flip.transfer flip and apic.
# Writes results/setting_flip_transfer_<device>_<backend>.md.
#   runs/bench/transfer.sh ROUNDS BACKEND BINARY [STEPS]
set -euo pipefail
exec "$(dirname "$0")/setting.sh" "$1" "$2" "$3" flip.transfer "flip apic" "${4:-40}"
