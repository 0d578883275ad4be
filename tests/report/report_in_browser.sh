#!/usr/bin/env bash
# magnav report's pages, opened in headless Chromium with no network and held to their runs'
# files (check_report_in_browser.py): one simulated run, the same with a limit it breaks,
# the paper's two runs compared, a simulate folder as it is (its figures drawn from its log), a logged run without a clock,
# a log without a pose, runs from two folders, and pages with a video linked and embedded.
# Each page must also say why a figure it cannot have is missing.
#   tests/report/report_in_browser.sh MAGNAV   (MAGNAV_KEEP_REPORTS=DIR keeps pages and screenshots)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/make_reports.sh"
in_report_folder report_in_browser "$1"

failed=0
page() {  # PAGE SHOTS ARGS...: the checker on one page
  local p=$1 shots=$2
  shift 2
  python3 "$check" "$p" --screenshots "$work/$shots" "$@" || failed=1
}
says() {  # PAGE TEXT: the page says it
  grep -qF "$2" "$1" || { echo "$1: does not say \"$2\"" >&2; failed=1; }
}
says_not() {  # PAGE TEXT: the page does not say it
  if grep -qF "$2" "$1"; then echo "$1: says \"$2\"" >&2; failed=1; fi
}
page one/report.html one --run one
page one.html one-checked --run one --limits limits.json
says one.html "✗ Failed: 1 of 4 checks."
page two/report.html two --run two/ir --run two/magnetic --comparison two
says two/report.html 'id="comparison-overlay"'
page sim.html sim --run sim-mag --limits limits.json
says sim.html 'id="run-paper-magnetic-overlay"'
says_not sim.html "analyse the log with --figures"
page course/report.html course --run course
says course/report.html "No pitch figure: the log has no pitch"
page nopose/report.html nopose --run nopose
says nopose/report.html "No overlay: the log has no pose"
page mixed.html mixed --run one --run course
says mixed.html "No comparison figures: these runs come from different folders."
page linked.html linked --run two/ir --run two/magnetic --comparison two
says linked.html '<video controls preload="none" src="clip.mp4">'
page embedded.html embedded --run one
says embedded.html 'src="data:video/mp4;base64,YSBzdGFuZC1pbiBmb3IgYSB2aWRlbzo'
if [ -n "${MAGNAV_KEEP_REPORTS:-}" ]; then
  mkdir -p "$MAGNAV_KEEP_REPORTS" && cp -r "$work"/. "$MAGNAV_KEEP_REPORTS"/
fi
[ "$failed" = 0 ] || { echo "report_in_browser: a page failed (above)" >&2; exit 1; }
echo "report_in_browser: 9 pages, every figure drawn and every number equal to its metrics.json, at desktop, phone and print width"
