# One way to make a Python virtual environment, sourced by the scripts:
#
#   ensure_venv DIR WHAT PIP_ARGS...
#
# (Re)creates DIR with `python3 -m venv` and runs `pip install PIP_ARGS`
# (a `--` in them starts a second pip run, e.g. for `--no-deps`), unless
# DIR already holds a venv made with the same arguments and the same
# contents of every requirements file they name (a hash in DIR/.pins).
# WHAT says in the message what the venv is for.
ensure_venv() {
  local dir=$1 what=$2
  shift 2
  local pins arg files=()
  for arg in "$@"; do [ -f "$arg" ] && files+=("$arg"); done
  pins=$( { printf '%s\n' "$@"; [ ${#files[@]} -eq 0 ] || cat "${files[@]}"; } | sha256sum | cut -c1-16)
  if [ -x "$dir/bin/python" ] && [ "$(cat "$dir/.pins" 2>/dev/null)" = "$pins" ]; then
    return 0
  fi
  echo "==> creating $dir ($what)"
  rm -rf "$dir"
  python3 -m venv "$dir"
  local run=()
  for arg in "$@" --; do
    if [ "$arg" = -- ]; then
      [ ${#run[@]} -eq 0 ] || "$dir/bin/pip" install --quiet --disable-pip-version-check "${run[@]}"
      run=()
    else
      run+=("$arg")
    fi
  done
  echo "$pins" > "$dir/.pins"
}
