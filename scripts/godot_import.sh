#!/usr/bin/env bash
# Imports assets of a Godot 3 project with the editor, headless under xvfb-run, and ends the
# editor once they are imported. Godot 3.2's `-e --quit` can hang in its teardown after the
# import is done (seen under load, until a timeout), so this waits for each asset's import
# record (.import/NAME-HASH.md5, written last for each asset), gives the editor five seconds to
# exit, then ends the process group it started.
# Usage: godot_import.sh PROJECT_DIR ASSET...   (asset file names inside the project)
# Exit 0 when every asset was imported; 1 when not within $GODOT_IMPORT_SECONDS (default 300).
set -u
project=$1
shift
limit=${GODOT_IMPORT_SECONDS:-300}

imported() {
  local a
  for a in "$@"; do
    compgen -G "$project/.import/$a-*.md5" >/dev/null || return 1
  done
}

# setsid: the editor, xvfb-run and Xvfb get a process group of their own, ended together.
setsid xvfb-run -a godot3 --no-window --path "$project" -e --quit &
editor=$!
# True once the editor has exited, waiting at most $1 tenths of a second.
exited_within() {
  for _ in $(seq "$1"); do
    kill -0 "$editor" 2>/dev/null || return 0
    sleep 0.1
  done
  ! kill -0 "$editor" 2>/dev/null
}
deadline=$((SECONDS + limit))
while kill -0 "$editor" 2>/dev/null && [ "$SECONDS" -lt "$deadline" ]; do
  if imported "$@"; then
    exited_within 50 || true
    break
  fi
  sleep 0.2
done
if kill -0 "$editor" 2>/dev/null; then
  echo "godot_import.sh: ending the editor (pid $editor), which did not exit after the import" >&2
  kill -TERM -- "-$editor" 2>/dev/null
  exited_within 30 || kill -KILL -- "-$editor" 2>/dev/null
fi
wait "$editor" 2>/dev/null
if imported "$@"; then exit 0; fi
echo "godot_import.sh: not every asset was imported within $limit s: $*" >&2
exit 1
