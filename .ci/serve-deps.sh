#!/usr/bin/env bash
# System packages for the page's browser test (tests/test_page.py): Debian's chromium, driven
# by the playwright Python package that `make test` installs with the dev extra. Never run
# `playwright install` (it downloads its own browsers). Idempotent: does nothing when chromium
# is already installed.
set -euo pipefail
if ! command -v chromium >/dev/null 2>&1; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update
  $SUDO apt-get install -y chromium
fi
chromium --version
