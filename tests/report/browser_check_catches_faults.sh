#!/usr/bin/env bash
# The browser check must fail on a broken page: a figure taken out, a number changed, a
# failing check shown as passing, something fetched from outside the file, a page wider
# than a phone. Each fault is made in a copy of a good page; the check must exit 1 and
# name it, and must pass the page as it was.
#   tests/report/browser_check_catches_faults.sh MAGNAV
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/make_reports.sh"
in_report_folder browser_check_catches_faults "$1"

# FAULT: a Python expression over the page's text `h` that makes the fault.
python3 - <<'PY'
import re
h = open("one.html", encoding="utf-8").read()
faults = {
    # The overlay's drawing taken out of its figure.
    "no-figure": re.sub(r'(<figure id="run-magnetic-overlay"[^>]*>)<svg.*?</svg>', r"\1", h, count=1, flags=re.S),
    # The whole run's RMSE shown one unit higher than metrics.json has it.
    "wrong-number": re.sub(r'(data-path="overall.rmse_mm">)(\d+)', lambda m: m.group(1) + str(int(m.group(2)) + 1), h, count=1),
    # The broken limit shown as holding.
    "check-shown-passing": re.sub(r'<tr class="check fail"([^>]*)>(.*?)✗ fail', r'<tr class="check pass"\1>\2✓ pass', h, count=1, flags=re.S),
    # An image from the network.
    "fetch": h.replace("<main>", '<main><img src="http://192.0.2.1/logo.png" alt="">', 1),
    # Something wider than a phone.
    "too-wide": h.replace("<main>", '<main><div style="width: 900px">wide</div>', 1),
}
for name, page in faults.items():
    assert page != h, name + ": the fault was not made"
    open(name + ".html", "w", encoding="utf-8").write(page)
PY

failed=0
expect_fail() {  # FAULT TEXT: the check fails on FAULT.html and says TEXT
  local out rc=0
  out=$(python3 "$check" "$1.html" --run one --limits limits.json 2>&1) || rc=$?
  if [ "$rc" != 1 ] || ! grep -qF "$2" <<<"$out"; then
    echo "browser_check_catches_faults: $1: expected exit 1 saying \"$2\"; got $rc:" >&2
    echo "$out" >&2
    failed=1
  else
    echo "$1: caught: $(grep -F "$2" <<<"$out" | head -1)"
  fi
}
python3 "$check" one.html --run one --limits limits.json || { echo "browser_check_catches_faults: the good page failed" >&2; exit 1; }
expect_fail no-figure "one/overlay.svg is not drawn on the page"
expect_fail wrong-number "cell overall.rmse_mm shows"
expect_fail check-shown-passing "should show as failing"
expect_fail fetch "fetched from outside the file: http://192.0.2.1/logo.png"
expect_fail too-wide "phone: the page is"
[ "$failed" = 0 ] || exit 1
echo "browser_check_catches_faults: every fault caught"
