# The tally of a shell test script's checks, sourced from the repository's
# root after setting TALLY, the label of the script's summary line:
#   run NAME COMMAND...   runs COMMAND and counts its exit status
#   ok NAME, fail NAME    count a check that the script decided itself
#   tally                 prints "TALLY: N passed, M failed"; fails if M > 0
passed=0
failed=0
ok() {
  passed=$((passed + 1))
  echo "  ok: $*"
}
fail() {
  failed=$((failed + 1))
  echo "$TALLY: FAILED: $*" >&2
}
run() {
  local name="$1"
  shift
  if "$@"; then ok "$name"; else fail "$name"; fi
}
tally() {
  echo "$TALLY: $passed passed, $failed failed"
  [ "$failed" = 0 ]
}
