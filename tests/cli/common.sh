# Sourced by the command-line tests: their arguments (the uamc binary, the source tree), a
# temporary folder removed on exit, the failure flag, and expect().
UAMC=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
expect() {  # expect CODE DESCRIPTION -- command...
  local want=$1 what=$2; shift 3
  "$@" > "$T/out.txt" 2> "$T/err.txt"
  local got=$?
  if [ "$got" != "$want" ]; then
    echo "FAIL: $what: exit $got, expected $want"; cat "$T/err.txt"; fail=1
  else
    echo "ok: $what (exit $got)"
  fi
}
