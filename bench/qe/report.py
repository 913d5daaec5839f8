#!/usr/bin/env python3
"""The QE benchmark table: native, wasm and QEPCAD B side by side.

Reads the JSON lines of bench/qe/native.rs, bench/qe/wasm_qe.mjs and bench/qe/qepcad_bench.py
and prints a Markdown table (also written with --md FILE): per case the status of qeplan
(solved / unsupported / error), the times in ms, Q/N = QEPCAD B wall time / qeplan native,
Qs/N = QEPCAD's own time excluding its initialisation / qeplan native, W/N = wasm / native.
Ratios are shown only where both sides solved the case.

Usage: report.py native.jsonl wasm.jsonl qepcad.jsonl [--md FILE] [--env key=value ...]
"""
import json
import sys


def load(path):
    out = {}
    try:
        with open(path) as f:
            for line in f:
                line = line.strip()
                if line.startswith("{"):
                    d = json.loads(line)
                    if "name" in d:
                        out[d["name"]] = d
    except FileNotFoundError:
        pass
    return out


def ms(x):
    if x is None:
        return "—"
    return f"{x:.3f}" if x < 10 else f"{x:.1f}" if x < 1000 else f"{x:.0f}"


def ratio(a, b):
    if a is None or b is None or b <= 0:
        return "—"
    r = a / b
    return f"{r:.2f}×" if r < 10 else f"{r:.0f}×"


def main():
    args = sys.argv[1:]
    md, env, files = None, [], []
    i = 0
    while i < len(args):
        if args[i] == "--md":
            md = args[i + 1]
            i += 2
        elif args[i] == "--env":
            env.append(args[i + 1])
            i += 2
        else:
            files.append(args[i])
            i += 1
    native, wasm, qepcad = (load(f) for f in (files + ["", "", ""])[:3])
    lines = []
    for e in env:
        lines.append(f"- {e}")
    if env:
        lines.append("")
    lines.append("| case | qeplan | native ms | wasm ms | QEPCAD | QEPCAD ms | QEPCAD self ms | Q/N | Qs/N | W/N |")
    lines.append("|---|---|---:|---:|---|---:|---:|---:|---:|---:|")
    names = list(native) + [n for n in qepcad if n not in native]
    counts = {}
    for n in names:
        nv, wv, qv = native.get(n, {}), wasm.get(n, {}), qepcad.get(n, {})
        st = nv.get("status", "—")
        counts[st] = counts.get(st, 0) + 1
        solved = st == "solved"
        qs = qv.get("status", "—")
        q_ok = qs == "solved"
        lines.append("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
            n, st, ms(nv.get("ms")), ms(wv.get("ms")), qs,
            ms(qv.get("ms")) if qv.get("ms") is not None else ("timeout" if qs == "timeout" else "—"),
            ms(qv.get("self_ms")),
            ratio(qv.get("ms"), nv.get("ms")) if solved and q_ok else "—",
            ratio(qv.get("self_ms"), nv.get("ms")) if solved and q_ok else "—",
            ratio(wv.get("ms"), nv.get("ms")) if solved and wv.get("status") == "solved" else "—",
        ))
    lines.append("")
    lines.append("qeplan: " + ", ".join(f"{v} {k}" for k, v in sorted(counts.items())) +
                 f"; QEPCAD B: {sum(1 for v in qepcad.values() if v.get('status') == 'solved')} solved, "
                 f"{sum(1 for v in qepcad.values() if v.get('status') == 'timeout')} timed out")
    text = "\n".join(lines)
    print(text)
    if md:
        with open(md, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
