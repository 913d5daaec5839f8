#!/usr/bin/env python3
"""Budget benchmark: for each input family and budget, the time to the answer or the budget
error, the peak memory (getrusage of the child), and the ratio to the budget's nominal time
(budget / STEPS_PER_SECOND). One run; see bench/README.md.

Usage: driver.py QEPLAN_BINARY [--quick] [--only=FAMILY,...]
"""
import os
import re
import sys
import time

RATE = 10_000_000  # budget::STEPS_PER_SECOND
TIMEOUT = 60  # seconds; a run past it is reported as a failure of the cost model
MEM_LIMIT = 4 << 30  # bytes of address space per run; an abort past it is reported too


def chain(n):
    vs = ", ".join(f"x{i}" for i in range(n))
    atoms = " and ".join(f"x{i}^2 < x{(i + 1) % n}" for i in range(n))
    return f"ex {vs}: {atoms}"


def power_eq(k):
    return f"ex x, y: y = x^{k} and y^{k} > 2"


def big_power(e):
    # Powers of big coefficients (64-bit numbers to the e-th).
    return f"ex x: (12345678901234567891*x + 98765432109876543211)^{e} < 0"


def long_product(n):
    return "ex x: " + "*".join(f"(x - {i})" for i in range(1, n + 1)) + " < 0"


def square_product(n):
    # A product of n shifted squares, expanded by the parser, decided in one variable.
    return "ex x: " + "*".join(f"(x^2 - {2 * i + 1})" for i in range(n)) + " < -1"


def linear_vs(n):
    # Parametric linear constraints: virtual substitution's test points multiply.
    xs = [f"x{i}" for i in range(n)]
    atoms = []
    for i in range(n):
        terms = " + ".join(f"a{i}{j}*{xs[j]}" for j in range(n))
        atoms.append(f"{terms} < b{i}")
        atoms.append(f"{xs[i]} > c{i}")
    return f"ex {', '.join(xs)}: " + " and ".join(atoms)


def quad_vs(m):
    # m parametric quadratics in one variable, then a second variable: many guarded test points.
    atoms = [f"a{i}*x^2 + b{i}*x + c{i} < y" for i in range(m)]
    return "ex x, y: " + " and ".join(atoms) + " and y^2 < d"


OVERFLOW = {
    "lt": "ex x, y, z: x - y^1024 = 0 and y - z^4096 = 0 and x^1024 + z^2 < 1",
    "gt": "ex x, y, z: x - y^1024 = 0 and y - z^4096 = 0 and x^1024 > 1",
}

BUDGETS = [100_000, 1_000_000, 5_000_000, 50_000_000]

SCENES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "scenes")


def plan_obstacle(d, e):
    # Figure 1 with its disk replaced by an L^d ball written with 10^e-sized coordinates: a
    # high-degree obstacle with huge coefficients (the same region, so the verdict is known).
    import json
    with open(os.path.join(SCENES, "figure1-direct.json")) as f:
        v = json.load(f)
    k = "1" + "0" * e
    v["obstacles"] = [{"name": "ball", "region": f"({k}*x - 2*{k})^{d} + ({k}*y - 2*{k})^{d} <= {k}^{d}"}]
    return json.dumps(v)


def roots_dense(d, digits):
    # A dense polynomial of degree d with digits-digit coefficients (fixed seed).
    import random
    g = random.Random(d * 1000 + digits)
    terms = []
    for k in range(d, -1, -1):
        c = g.randrange(10 ** (digits - 1), 10 ** digits) * g.choice([-1, 1])
        terms.append(f"{c}*x^{k}" if k else str(c))
    return " + ".join(terms).replace("+ -", "- ")


def verify_huge(e):
    # The paper's worked example with its trajectory perturbed by 10^-e: exact checks on
    # coefficients of thousands of bits (the perturbed path violates the bounds or the goal).
    import json
    with open(os.path.join(SCENES, "worked-example-paper-numbers.json")) as f:
        v = json.load(f)
    den = "1" + "0" * e
    seg = v["trajectory"]["segments"][0]
    seg["position"][0][3] = f"{2 * 10 ** e + 1}/{den}"
    seg["position"][1][4] = f"{3 * 10 ** e + 7}/{2 * 10 ** e}"
    return json.dumps(v)


def real_cmp(e):
    # Two real algebraic numbers 10^-e apart (sqrt 2 and sqrt(2 + 10^-e)): comparing them
    # refines to e digits (issue 9: 5.6 s while charging 1,734 steps before the comparisons were
    # budgeted).
    k = "1" + "0" * e
    return f"ex x: x^2 - 2 > 0 and {k}*x^2 - (2*{k}+1) < 0 and x > 0"


def primes(n):
    out, k = [], 2
    while len(out) < n:
        if all(k % q for q in out if q * q <= k):
            out.append(k)
        k += 1
    return out


def roots_digits(n):
    # The product of x^2 - p over the first n primes, refined to 1000 digits (issue 9: 74 s
    # before the budget error when refinement charged per coefficient, not per bit).
    return "*".join(f"(x^2 - {q})" for q in primes(n))


def plan_duration(e):
    # The worked example with a fixed first duration of 10^e (issue 9: 6.4 s at any budget for
    # e = 3200, past 30 s for e = 5000).
    import json
    with open(os.path.join(SCENES, "worked-example.json")) as f:
        v = json.load(f)
    v["durations"] = ["1" + "0" * e, None, None]
    return json.dumps(v)


def cases(quick):
    budgets = BUDGETS[:3] if quick else BUDGETS
    for e in [300, 3000]:
        yield "real_cmp", e, real_cmp(e), budgets
    yield "roots_digits", 60, (["roots", "--digits", "1000"], roots_digits(60)), budgets
    for e in [3200, 5000]:
        yield "plan_duration", e, ("plan", plan_duration(e)), budgets
    for d, e in [(8, 100), (8, 1000), (20, 400)]:
        yield "plan_obstacle", f"{d}/{e}", ("plan", plan_obstacle(d, e)), budgets
    for d, digits in [(100, 300), (300, 1000)]:
        yield "roots_dense", f"{d}/{digits}", ("roots", roots_dense(d, digits)), budgets
    for e in [300, 3000]:
        yield "verify_huge", e, ("verify", verify_huge(e)), budgets
    for n in [6, 8, 10, 24, 26, 28, 30]:
        yield "chain", n, chain(n), budgets
    for k in [30, 100, 300, 3000, 10000]:
        yield "power_eq", k, power_eq(k), budgets
    for name, f in OVERFLOW.items():
        yield "overflow", name, f, budgets[:1]
    for e in [100, 300]:
        yield "big_power", e, big_power(e), budgets
    for n in [40, 120]:
        yield "long_product", n, long_product(n), budgets
    for n in [6, 10]:
        yield "square_product", n, square_product(n), budgets
    for n in [2, 3]:
        yield "linear_vs", n, linear_vs(n), budgets
    for m in [2, 3, 4]:
        yield "quad_vs", m, quad_vs(m), budgets


def read_all(fd):
    """Everything readable from `fd` until end of file."""
    out = b""
    while chunk := os.read(fd, 65536):
        out += chunk
    return out


def limit_memory():
    import resource
    resource.setrlimit(resource.RLIMIT_AS, (MEM_LIMIT, MEM_LIMIT))


TIME = "/usr/bin/time" if os.path.exists("/usr/bin/time") else None


def run_measured(binary, formula, budget):
    """`formula` is the text for `qe`, or a pair (command, standard input)."""
    command, formula = formula if isinstance(formula, tuple) else ("qe", formula)
    command = command if isinstance(command, list) else [command]
    """One run: (exit code, wall s, cpu s, peak RSS KiB, first stderr line).

    Peak memory is the binary's own: `/usr/bin/time -f %M` when present, else getrusage of a
    forked child (whose figure includes this Python's own resident size as a floor, since Linux
    keeps the maximum across exec).
    """
    if TIME:
        import subprocess
        import tempfile
        with tempfile.NamedTemporaryFile("r") as tf:
            t0 = time.perf_counter()
            p = subprocess.Popen(
                [TIME, "-o", tf.name, "-f", "%U %S %M", binary, *command, "--budget", str(budget), "-"],
                stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, preexec_fn=limit_memory,
            )
            try:
                _, err = p.communicate(formula.encode(), timeout=TIMEOUT)
            except subprocess.TimeoutExpired:
                p.kill()
                p.communicate()
                return -9, TIMEOUT, TIMEOUT, 0, ""
            wall = time.perf_counter() - t0
            fields = tf.read().split()[-3:]
            user, system, rss = float(fields[0]), float(fields[1]), int(fields[2])
            lines = [l for l in err.decode(errors="replace").splitlines() if not l.startswith(("Command exited", "Command terminated"))]
            return p.returncode if p.returncode == 0 else _code(p.returncode, err), wall, user + system, rss, (lines[0] if lines else "")
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(r)
        limit_memory()
        fd = os.open("/dev/null", os.O_WRONLY)
        inp_r, inp_w = os.pipe()
        err_r, err_w = os.pipe()
        child = os.fork()
        if child == 0:
            os.dup2(inp_r, 0)
            os.dup2(fd, 1)
            os.dup2(err_w, 2)
            os.execv(binary, [binary, *command, "--budget", str(budget), "-"])
        os.close(inp_r)
        os.close(err_w)
        os.write(inp_w, formula.encode())
        os.close(inp_w)
        t0 = time.perf_counter()
        import signal
        signal.signal(signal.SIGALRM, lambda *_: os.kill(child, signal.SIGKILL))
        signal.alarm(TIMEOUT)
        errtext = read_all(err_r)
        _, status, ru = os.wait4(child, 0)
        dt = time.perf_counter() - t0
        code = os.waitstatus_to_exitcode(status)
        msg = errtext.decode(errors="replace").strip().splitlines()
        msg = msg[0] if msg else ""
        os.write(w, f"{code}\t{dt}\t{ru.ru_utime + ru.ru_stime}\t{ru.ru_maxrss}\t{msg}".encode())
        os._exit(0)
    os.close(w)
    data = read_all(r)
    os.waitpid(pid, 0)
    code, dt, cpu, rss, msg = data.decode().split("\t", 4)
    return int(code), float(dt), float(cpu), int(rss), msg


def _code(returncode, err):
    """/usr/bin/time exits with the child's status, or 128 + signal (and says so)."""
    m = re.search(rb"Command terminated by signal (\d+)", err)
    return -int(m.group(1)) if m else returncode


def outcome(code, msg):
    if code == 0:
        return "answer"
    if code == -9:
        return "TIMEOUT"
    if code < 0:
        return f"SIGNAL {-code}"
    if code == 3:
        m = re.search(r"ran out during ([^(]+?)(?: \(|$)", msg)
        if m:
            return f"budget: {m.group(1)}"
        m = re.search(r"degree too large in ([^:]+):", msg)
        if m:
            return f"degree cap: {m.group(1)}"
        m = re.search(r"^error: (.+?) would build one object", msg)
        if m:
            return f"object cap: {m.group(1)}"
        return "budget"
    if code == 2:
        return "unsupported" if "unsupported" in msg else "bad input"
    return f"exit {code}"


def main():
    binary = sys.argv[1]
    quick = "--quick" in sys.argv
    # --only fam1,fam2: just those families (e.g. `--only real_cmp,roots_digits`).
    only = next((a.split("=", 1)[1].split(",") for a in sys.argv if a.startswith("--only=")), None)
    print(f"# qeplan budget benchmark: rate {RATE} steps/s, timeout {TIMEOUT} s, address space {MEM_LIMIT >> 30} GiB")
    print(f"# cpu = user + system seconds of the binary; x nominal = cpu / (budget / rate); peak = max RSS")
    print(f"{'family':<15} {'n':>6} {'budget':>10} {'nominal s':>9} {'wall s':>7} {'cpu s':>7} {'x nominal':>9} {'peak MB':>8}  outcome")
    worst = (0.0, "")
    rates = []
    for fam, n, formula, budgets in cases(quick):
        if only and fam not in only:
            continue
        for b in budgets:
            code, wall, cpu, rss, msg = run_measured(binary, formula, b)
            nominal = b / RATE
            ratio = cpu / nominal
            out = outcome(code, msg)
            if out.startswith("budget:") and cpu >= 0.1:  # CPU times are counted in 10 ms ticks
                rates.append(b / cpu)
                if ratio > worst[0]:
                    worst = (ratio, f"{fam} {n} at {b}")
            print(f"{fam:<15} {n!s:>6} {b:>10} {nominal:>9.3f} {wall:>7.3f} {cpu:>7.3f} {ratio:>9.2f} {rss / 1024:>8.1f}  {out}", flush=True)
    big = sorted(r for r in rates)
    if big:
        print(f"# steps per cpu second over the runs that ran out of steps after 0.1 s or more: median {big[len(big) // 2]:.3g}, min {big[0]:.3g}, max {big[-1]:.3g}")
    print(f"# worst cpu time to the budget error / nominal: {worst[0]:.2f} ({worst[1]})")


if __name__ == "__main__":
    main()
