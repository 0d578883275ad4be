# Sourced by the report tests: the runs and their pages, made by magnav in the current
# folder from the bundled scenarios and fixtures. Needs $bin (magnav) and $src (the repo).
#   one/          a simulated run analysed: one run's folder and one/report.html
#   one.html      the same run with a limits file that it breaks once (magnav check --html)
#   two/          the paper's comparison: IR and magnetic analysed together (two/report.html)
#   sim-mag/      a simulate folder as it is, no figures (sim.html)
#   course/       a logged run without a clock or pitch on a course of points (course/report.html)
#   nopose/       a log with a distance along the line but no pose (nopose/report.html)
#   mixed.html    runs from two folders: no comparison figures, said so
#   linked.html, embedded.html   two's and one's pages with a video linked, and embedded
sc="$src/scenarios"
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
