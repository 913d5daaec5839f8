#!/usr/bin/env python3
"""The curved-family benchmark (issue 12): per curved scene the verdict, the native time of
`qeplan plan` (best of N runs, process start included), the segments, the candidates certified
exactly by the curved search (summed over segments), the size of the refinement's time set S
(the largest over segments; `all` when the whole-segment sentence decided instead), and the parameter region of segment 0 (`formula` when the QE
engine computed it, `null` when it ran out of its share, `—` when the family has none).
Writes a Markdown table to stdout.

    python3 bench/curved.py [path/to/qeplan] [runs]
"""
import glob, json, os, resource, subprocess, sys, time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
exe = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "target", "release", "qeplan")
runs = int(sys.argv[2]) if len(sys.argv) > 2 else 5
scenes = sorted(glob.glob(os.path.join(root, "examples", "scenes", "curved-*.json")))
scenes.append(os.path.join(root, "examples", "scenes", "figure1-direct.json"))

def cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime

def once(path):
    t0, c0 = time.perf_counter(), cpu()
    out = subprocess.run([exe, "plan", path], capture_output=True, text=True, check=True).stdout
    return time.perf_counter() - t0, cpu() - c0, json.loads(out)

# The cost of starting the process, to read the figures against.
t0 = time.perf_counter()
for _ in range(runs):
    subprocess.run([exe, "--version"], capture_output=True)
start_ms = (time.perf_counter() - t0) / runs * 1000

print("| scene | verdict | certificate | native ms | CPU ms | segments | candidates | \\|S\\| | decided by | region |")
print("|---|---|---|---:|---:|---:|---:|---:|---|---|")
for path in scenes:
    results = [once(path) for _ in range(runs)]
    best, _, out = min(results, key=lambda r: r[0])
    best_cpu = min(r[1] for r in results)
    segs = out["segments"]
    cs = [s.get("curved") for s in segs if s.get("curved")]
    c = cs[0] if cs else {}
    verdict = {True: "feasible", False: "infeasible", None: "unknown"}[out["feasible"]]
    whole = any(x.get("whole_segment") for x in cs)
    cert = "ok" if (out.get("certificate") or {}).get("ok") else ("whole segment" if whole and out["feasible"] is False else ("time set" if c.get("times") and out["feasible"] is False else "—"))
    by = "curved search" if c.get("witness_input") else ("curved whole segment (CAD)" if whole else ("curved refinement" if c and out["feasible"] is False else ("curved: unknown" if c else "existing path")))
    cand = sum(x.get("candidates_tried", 0) for x in cs) if cs else "—"
    size = "all" if whole else (max(len(x.get("times", [])) for x in cs) if cs else "—")
    reg = segs[0].get("parameter_region")
    region = "—" if reg is None else ("formula" if reg.get("formula") else "null")
    print(f"| {os.path.basename(path)[:-5]} | {verdict} | {cert} | {best * 1000:.1f} | {best_cpu * 1000:.0f} | {len(segs)} | {cand} | "
          f"{size} | {by} | {region} |")
print(f"\nProcess start (`qeplan --version`): {start_ms:.1f} ms, included in every figure; best of {runs} runs (wall and CPU = user + system of the process, each the best; CPU is the steadier figure on a loaded machine, at microsecond resolution from getrusage).")
