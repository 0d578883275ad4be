"""examples/robot.csv: a robot's odometry log in its own names and units, as a ROS or
microcontroller logger writes one (stamp in ms, odom_x/odom_y in metres, odom_yaw in
radians, every 50 ms), made from the axle's pose of a simulated paper-magnetic run.

    build/magnav simulate scenarios/paper-magnetic.json --out /tmp/run
    python3 examples/make_robot_log.py /tmp/run/telemetry.csv > examples/robot.csv
"""
import csv
import sys

rows = csv.DictReader(open(sys.argv[1]))
out = csv.writer(sys.stdout, lineterminator="\n")
out.writerow(["stamp", "odom_x", "odom_y", "odom_yaw"])
next_ms = 0.0
for r in rows:
    ms = float(r["t_s"]) * 1000.0
    if ms + 1e-9 < next_ms:
        continue
    next_ms += 50.0
    out.writerow([f"{ms:.0f}", f"{float(r['x_mm']) / 1000:.5f}", f"{float(r['y_mm']) / 1000:.5f}", f"{float(r['heading_rad']):.4f}"])
