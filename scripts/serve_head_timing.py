#!/usr/bin/env python3
"""Times `swabplan serve`'s answers to head updates through the pipe (writing the request line
to reading the answer line), each on a fresh service over scenes/clinic.yaml:
- `continue`: the head 1 mm nearer 1.05 s into `insert`;
- `replanned`: the head 60 mm nearer at the same time (the case of
  `cargo bench -p swabplan-tasks --bench replan -- replanned_remainder`);
- `reanchored`: with `--head-speed-mm-s 0`, the head turned 2 degrees about its z at 16 s
  (sampling), reported with uncertainty 0 (the bench's `reanchored_2deg`).

Usage, from the repository's root: python3 scripts/serve_head_timing.py target/release/swabplan RUNS
Prints the median, least and most of each (ms). Timings vary with the machine: see BENCHMARKS.md.
"""
import json, math, shutil, statistics, subprocess, sys, tempfile, time
exe, runs = sys.argv[1], int(sys.argv[2])
def rot(yaw, pitch):  # Rz(yaw) Ry(pitch)
    cy, sy, cp, sp = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch)
    return [[cy*cp, -sy, cy*sp], [sy*cp, cy, sy*sp], [-sp, 0, cp]]
R = rot(math.pi, -math.radians(10))
home = [700.0, 0.0, 1200.0]
def moved(dx):
    return [home[i] + R[i][0]*dx for i in range(3)] + [0.0, -10.0, 180.0]
def ask(p, req):
    """Writes one request line and reads its answer line: (answer, ms)."""
    t0 = time.perf_counter(); p.stdin.write(json.dumps(req) + "\n"); p.stdin.flush()
    line = p.stdout.readline(); return json.loads(line), (time.perf_counter() - t0) * 1e3
times = {"replanned": [], "continue": []}
for k in range(runs):
    out = tempfile.mkdtemp(prefix="swabplan-serve-timing-")
    p = subprocess.Popen([exe, "serve", "scenes/clinic.yaml", "--out", out], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)
    plan, _ = ask(p, {"type": "plan"}); gate = plan["gate"]["t"]
    ask(p, {"type": "confirm"})
    for name, dx in (("continue", 1.0), ("replanned", 60.0)):
        a, ms = ask(p, {"type": "head", "t": gate + 1.05, "pose": moved(dx)})
        if a.get("decision") != name:
            print("unexpected", name, a, file=sys.stderr); continue
        times[name].append(ms)
    ask(p, {"type": "shutdown"}); p.wait(); shutil.rmtree(out, ignore_errors=True)
for n, v in times.items():
    if v: print(n, "median %.1f ms (%.1f-%.1f, %d)" % (statistics.median(v), min(v), max(v), len(v)))
# `reanchored`: fresh services with --head-speed-mm-s 0, the head turned 2° about its z at 16 s
# (sampling), reported with uncertainty 0 (the bench's `reanchored_2deg`).
def mul(A, B): return [[sum(A[i][k]*B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
c, s = math.cos(math.radians(2)), math.sin(math.radians(2))
R2 = mul(R, [[c, -s, 0], [s, c, 0], [0, 0, 1]])
pitch = -math.asin(R2[2][0]); roll = math.atan2(R2[2][1], R2[2][2]); yaw = math.atan2(R2[1][0], R2[0][0])
turned = home + [math.degrees(roll), math.degrees(pitch), math.degrees(yaw)]
re = []
for k in range(runs):
    out = tempfile.mkdtemp(prefix="swabplan-serve-timing-")
    p = subprocess.Popen([exe, "serve", "scenes/clinic.yaml", "--out", out, "--head-speed-mm-s", "0"], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)
    ask(p, {"type": "plan"}); ask(p, {"type": "confirm"})
    a, ms = ask(p, {"type": "head", "t": 16.0, "pose": turned, "uncertainty": {"position_mm": 0, "angle_deg": 0}})
    if a.get("decision") == "reanchored": re.append(ms)
    else: print("unexpected reanchored", a, file=sys.stderr)
    ask(p, {"type": "shutdown"}); p.wait(); shutil.rmtree(out, ignore_errors=True)
if re: print("reanchored median %.1f ms (%.1f-%.1f, %d)" % (statistics.median(re), min(re), max(re), len(re)))
