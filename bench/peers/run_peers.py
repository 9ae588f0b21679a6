#!/usr/bin/env python3
"""Runs RockLab's bench cases and the same cases in LAMMPS, LIGGGHTS and YADE, interleaved
(round 1: every code once, round 2: every code again, ...), one thread each, and prints CPU
nanoseconds per particle-step of the timed loop (min / median over the rounds) with the contact
network each code ends with. Called by run_peers.sh (which installs the peers); see README.md.

CPU time of the timed loop: RockLab's bench reports it itself (process CPU clock around the timed
steps); YADE's deck measures it in-process (getrusage around O.run); LAMMPS and LIGGGHTS are run
twice per round, with and without the timed steps, and the difference of the processes' CPU times
(user + sys, getrusage of the child) is the timed loop's (setup, read_data and warm-up cancel).
"""
import argparse, json, os, resource, statistics, subprocess, sys, time

HERE = os.path.dirname(os.path.abspath(__file__))


def child_cpu(cmd, cwd, env=None):
    """Runs cmd, returns (cpu seconds of the child, its stdout)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=env)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        sys.stderr.write(p.stdout[-3000:] + p.stderr[-3000:])
        raise RuntimeError("failed: " + " ".join(cmd))
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, p.stdout


def contacts(out):
    for line in out.splitlines():
        if line.startswith("PEER_CONTACTS"):
            f = line.split()
            return {"pairs": float(f[2]), "walls": float(f[4]), "atoms": float(f[6])}
    raise RuntimeError("no PEER_CONTACTS line in the output")


def lammps_vars(cfg, steps):
    w = cfg["walls"]
    v = {"data": cfg["lammps_data"], "dt": cfg["dt"], "skin": cfg["skin"], "kn": cfg["kn"],
         "kt": cfg["kt"], "mu": cfg["mu"], "gn": cfg["gamma_n"], "gnw": cfg["gamma_n_wall"],
         "cn": 2 * cfg["beta_n"] * (0.5 * cfg["mean_mass"] * cfg["kn"]) ** 0.5,
         "cnw": 2 * cfg["beta_n"] * (cfg["mean_mass"] * cfg["wall_kn"]) ** 0.5, "g": cfg["g"], "warm": cfg["warmup_steps"], "steps": steps}
    v.update(w)
    args = []
    for k, x in v.items():
        args += ["-var", k, repr(x) if isinstance(x, float) else str(x)]
    return args


def run_mdlike(exe, deck, cfg, work, env):
    """LAMMPS or LIGGGHTS: CPU(warm-up + timed) - CPU(warm-up only)."""
    log_full, log_short = os.path.join(work, "full.log"), os.path.join(work, "short.log")
    full = [exe, "-in", os.path.join(HERE, deck), "-log", log_full] + lammps_vars(cfg, cfg["steps"])
    short = [exe, "-in", os.path.join(HERE, deck), "-log", log_short] + lammps_vars(cfg, 0)
    c_full, out = child_cpu(full, work, env)
    c_short, _ = child_cpu(short, work, env)
    return c_full - c_short, contacts(out + open(log_full).read())


CODES = {
    "lammps-gran": ("lmp", "lammps_granular.in"),
    "lammps-granular": ("lmp", "lammps_pair_granular.in"),
    "liggghts": ("liggghts", "liggghts_granular.in"),
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rocklab", required=True, help="the rocklab executable")
    ap.add_argument("--case", action="append", help="bench case (repeatable)")
    ap.add_argument("--codes", default="rocklab,lammps-gran,lammps-granular,liggghts,yade")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--work", default="peers_out")
    ap.add_argument("--out", default="peers.json")
    a = ap.parse_args()
    cases = a.case or ["granular-dense-20k"]
    codes = a.codes.split(",")
    os.makedirs(a.work, exist_ok=True)
    work = os.path.abspath(a.work)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    # The cases' particles and parameters, as RockLab builds them.
    exp = [a.rocklab, "bench", "--export-peers", work]
    for c in cases:
        exp += ["--case", c]
    subprocess.run(exp, check=True, stdout=subprocess.DEVNULL)
    results = []
    print("load average at start: %.2f %.2f %.2f" % os.getloadavg(), flush=True)
    for r in range(a.rounds):
        for case in cases:
            cfg = json.load(open(os.path.join(work, case + ".json")))
            n, steps = cfg["particles"], cfg["steps"]
            for code in codes:
                if code == "yade" and cfg["bonds"] > 0:
                    continue
                t0 = time.time()
                if code == "rocklab":
                    js = os.path.join(work, "rocklab_%s.json" % case)
                    subprocess.run([a.rocklab, "bench", "--case", case, "--max-threads", "1",
                                    "--out", js], check=True, stdout=subprocess.DEVNULL, env=env)
                    res = json.load(open(js))["results"][0]
                    ns = res["cpu_ns_per_particle_step"]
                    con = {"pairs": None, "walls": None, "touching": res["touching_contacts"],
                           "atoms": n}
                elif code == "yade":
                    cpu, out = child_cpu(["yade", "-j1", "-n", "-x",
                                          os.path.join(HERE, "yade_granular.py"),
                                          os.path.join(work, case + ".json")], work, env)
                    cpu = float([l for l in out.splitlines() if l.startswith("PEER_CPU")][0].split()[1])
                    ns = 1e9 * cpu / (n * steps)
                    con = contacts(out)
                else:
                    exe, deck = CODES[code]
                    cpu, con = run_mdlike(exe, deck, cfg, work, env)
                    ns = 1e9 * cpu / (n * steps)
                if con.get("pairs") is not None:
                    con["touching"] = con["pairs"] + con["walls"]
                results.append({"round": r, "case": case, "code": code, "ns": ns,
                                "contacts": con, "load": os.getloadavg()[0],
                                "wall_s": time.time() - t0})
                print("round %d %-20s %-16s %8.1f ns/pstep  contacts %s  load %.1f" %
                      (r + 1, case, code, ns, con["touching"], os.getloadavg()[0]), flush=True)
    json.dump(results, open(a.out, "w"), indent=1)
    print("\n| case | code | touching contacts / particle | CPU ns per particle-step, min / median | RockLab's median / the code's |")
    print("|---|---|---|---|---|")
    for case in cases:
        rows = [x for x in results if x["case"] == case]
        med = {}
        for code in codes:
            v = [x["ns"] for x in rows if x["code"] == code]
            if v:
                med[code] = statistics.median(v)
        for code in codes:
            v = [x for x in rows if x["code"] == code]
            if not v:
                continue
            ns = [x["ns"] for x in v]
            cp = v[-1]["contacts"]["touching"] / v[-1]["contacts"]["atoms"]
            ratio = med.get("rocklab", float("nan")) / statistics.median(ns)
            print("| %s | %s | %.3f | %.0f / %.0f | %.2f |" % (case, code, cp, min(ns),
                                                              statistics.median(ns), ratio))


if __name__ == "__main__":
    main()
