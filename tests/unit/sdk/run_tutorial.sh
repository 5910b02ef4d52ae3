#!/usr/bin/env bash
# Runs docs/writing-a-plugin.md literally: every fenced block announced by
#   <!-- tutorial: run -->        is run as shell commands, and every one by
#   <!-- tutorial: file NAME -->  is written to NAME (relative to the folder the
#                                 commands have reached at that point),
# in document order, in one bash session started in an empty folder. Blocks
# without a marker (the clone-and-build step, sample output) are not run.
#
# usage: run_tutorial.sh DOC CONTACTID_BUILD WORK_DIR
#   CONTACTID_BUILD  the contactid build tree under test (stands in for the
#                    tutorial's "build contactid" step)
#   WORK_DIR         emptied, then holds prefix/ (the install) and the session
set -euo pipefail

doc=$1
build=$2
work=$3

rm -rf "$work"
mkdir -p "$work/session"
script="$work/tutorial.sh"

# Marker lines switch the next fenced block on; the block's lines are copied
# (run) or wrapped in a quoted here-document (file).
awk '
  /^<!-- tutorial: run -->$/         { mode = "run"; next }
  /^<!-- tutorial: file [^ ]+ -->$/  { mode = "file"; name = $4; next }
  /^```/ {
    if (inside) {
      if (active == "file") print "CONTACTID_TUTORIAL_EOF"
      inside = 0; active = ""; next
    }
    inside = 1; active = mode; mode = ""
    if (active == "file") print "cat > " name " <<'\''CONTACTID_TUTORIAL_EOF'\''"
    next
  }
  inside && active != "" { print }
' "$doc" > "$script"

if ! grep -q . "$script"; then
  echo "run_tutorial.sh: no tutorial blocks found in $doc" >&2
  exit 1
fi

# The tutorial's two variables; nothing else of the caller's environment
# that could make a broken install work by accident.
export CONTACTID_BUILD=$build
export CONTACTID_PREFIX=$work/prefix
unset LD_LIBRARY_PATH CONTACTID_PLUGIN_PATH CMAKE_PREFIX_PATH
cd "$work/session"
echo "== running the tutorial's steps ($script)"
bash -euo pipefail -x "$script"
echo "== tutorial done"
