#!/usr/bin/env bash
# Runs a command with an X display: the current one if DISPLAY is set, else a private Xvfb
# started here (and stopped afterwards). Xvfb reports its display number on a file descriptor
# once it accepts connections (-displayfd), so nothing waits on a guess.
set -euo pipefail

if [ -n "${DISPLAY:-}" ]; then
  exec "$@"
fi
command -v Xvfb >/dev/null || { echo "with-display: Xvfb is missing (scripts/install-deps.sh installs xvfb)" >&2; exit 1; }

fifo=$(mktemp -u /tmp/lucerna-xvfb.XXXXXX)
mkfifo "$fifo"
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3>"$fifo" >/dev/null 2>&1 &
xvfb=$!
trap 'kill "$xvfb" 2>/dev/null || true; rm -f "$fifo"' EXIT
if ! read -r -t 30 number <"$fifo"; then
  echo "with-display: Xvfb did not start within 30 s" >&2
  exit 1
fi
export DISPLAY=":$number"
"$@"
