#!/usr/bin/env python3
"""Exists-forall sentences through `qeplan qe` (issue 12's speed target: the paper's formula (10)
in its three forms under 1 s each natively).

Runs the release binary on every case of tests/golden/qe/ef.qe (or the names given), best of
QEPLAN_BENCH_RUNS runs (default 5) of wall time per case (process start included), and prints
a Markdown table: verdict, the expected one, time, budget steps, the certificate's size
(witness or |S|), candidates certified and refinement rounds.

    cargo build --release && python3 bench/qe/ef.py [case names...]
"""
import json
import os
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.path.join(ROOT, "target", "release", "qeplan")
CASES = os.path.join(ROOT, "tests", "golden", "qe", "ef.qe")


def cases():
    out, cur = [], None
    with open(CASES) as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("# "):
                cur = {"name": line[2:].strip()}
                out.append(cur)
            elif cur is not None and line.startswith("input:"):
                cur["input"] = line[len("input:"):].strip()
            elif cur is not None and line.startswith("expected:"):
                cur["expected"] = line[len("expected:"):].strip()
    return out


def main():
    if not os.access(BIN, os.X_OK):
        sys.exit(f"{BIN} is missing: run `cargo build --release` first")
    runs = int(os.environ.get("QEPLAN_BENCH_RUNS", "5"))
    wanted = set(sys.argv[1:])
    status = 0
    print("| case | verdict | expected | best ms | steps | certificate | candidates | rounds |")
    print("|---|---|---|---|---|---|---|---|")
    for c in cases():
        if wanted and c["name"] not in wanted:
            continue
        best, reply = None, None
        for _ in range(runs):
            t0 = time.perf_counter()
            p = subprocess.run([BIN, "qe", "--json", c["input"]], capture_output=True, text=True)
            dt = time.perf_counter() - t0
            if p.returncode != 0:
                reply = {"result": "error: " + p.stderr.strip()[:120]}
                break
            reply = json.loads(p.stdout)
            best = dt if best is None else min(best, dt)
        ef = reply.get("exists_forall") or {}
        if ef.get("kind") == "witness":
            cert = "witness " + ", ".join(f"{v['variable']} = {v['value']}" for v in ef["witness"])
        elif ef.get("kind") == "time set":
            cert = f"|S| = {len(ef['times'])}: " + ", ".join(f"{ef['variable']} = {i['time']}" for i in ef["times"])
        else:
            cert = "(not by the exists-forall decision: " + reply.get("method", "")[:80] + ")"
        if reply.get("result") != c.get("expected"):
            status = 1
        ms = f"{best * 1000:.1f}" if best is not None else "-"
        print(f"| {c['name']} | {reply.get('result')} | {c.get('expected')} | {ms} | {reply.get('steps', '-')} | {cert} | {ef.get('candidates', '-')} | {ef.get('rounds', '-')} |")
    sys.exit(status)


if __name__ == "__main__":
    main()
