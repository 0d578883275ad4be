# Sourced by the report tests: `in_report_folder NAME MAGNAV` checks for the browser
# (exit 77 without it, 1 when MAGNAV_REQUIRE_BROWSER=1), moves into a fresh folder removed
# on exit, and makes there, with magnav, from the bundled scenarios and fixtures:
#   one/          a simulated run analysed: one run's folder and one/report.html
#   one.html      the same run with a limits file that it breaks once (magnav check --html)
#   two/          the paper's comparison: IR and magnetic analysed together (two/report.html)
#   sim-mag/      a simulate folder as it is, no figures in it: the report draws them (sim.html)
#   course/       a logged run without a clock or pitch on a course of points (course/report.html)
#   nopose/       a log with a distance along the line but no pose (nopose/report.html)
#   mixed.html    runs from two folders: no comparison figures, said so
#   linked.html, embedded.html   two's and one's pages with a video linked, and embedded
in_report_folder() {
  name=$1
  bin=$(realpath "$2")
  src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
  sc="$src/scenarios"
  check="$src/tests/report/check_report_in_browser.py"
  if ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null; then
    echo "$name: chromium and chromedriver are not installed (scripts/test.sh installs them)"
    [ "${MAGNAV_REQUIRE_BROWSER:-0}" = 1 ] && exit 1
    exit 77
  fi
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  cd "$work"
  make_reports >log.txt 2>&1 || { tail -5 log.txt >&2; echo "$name: making the reports failed" >&2; exit 1; }
}

make_reports() {
  "$bin" simulate "$sc/paper-magnetic.json" --out sim-mag
  "$bin" simulate "$sc/paper-ir.json" --out sim-ir
  "$bin" analyze sim-mag/telemetry.csv --track "$sc/tracks/paper.json" --name magnetic --report --out one
  cat >limits.json <<'JSON'
{"limits": [
  {"path": "status", "equals": "completed"},
  {"path": "overall.rmse_mm", "max": 0.5},
  {"path": "by_kind.turn90.max_abs_mm", "min": 0, "max": 100},
  {"path": "distance_mm", "min": 100}
]}
JSON
  if "$bin" check one/metrics.json --limits limits.json --html one.html; then
    echo "make_reports: the limits were to fail once" >&2
    return 1
  fi
  "$bin" analyze sim-ir/telemetry.csv sim-mag/telemetry.csv --name IR --name magnetic --channel true --channel estimated \
    --track "$sc/tracks/paper.json" --report --out two
  "$bin" report sim-mag --limits limits.json --out sim.html
  "$bin" analyze "$src/tests/fixtures/competition-run.csv" --track "$src/tests/fixtures/competition-course.csv" --report --out course
  python3 - <<'PY'
import csv
with open("sim-mag/telemetry.csv", newline="") as f, open("nopose.csv", "w", newline="") as g:
    rows = csv.DictReader(f)
    keep = ["t_s", "s_odom_mm", "e_est_mm", "pitch_deg"]
    w = csv.writer(g)
    w.writerow(keep)
    for r in rows:
        w.writerow([r[k] for k in keep])
PY
  "$bin" analyze nopose.csv --track "$sc/tracks/paper.json" --report --out nopose
  "$bin" report one course --out mixed.html
  printf 'a stand-in for a video: the page must not load it until played' >clip.mp4
  "$bin" report two --video clip.mp4 --out linked.html
  "$bin" report one --video clip.mp4 --embed-videos --out embedded.html
}
