#!/usr/bin/env python3
"""Peer race: the same packings, the same physics, ours against LIGGGHTS and LAMMPS, one thread each.

For each workload it exports the packing with race_ours (a LAMMPS data file), writes the peers'
inputs, then alternates runs (ours, LIGGGHTS, LAMMPS, ours, ...) and reports medians of particle-steps
per second of the stepping loop (each code's own loop timer: LAMMPS/LIGGGHTS "Loop time", ours the
same loop) and the ratio ours/theirs. It also compares the physics of the raced run after 100 steps:
sphere-sphere contact count and kinetic energy (translational + rotational).

Same physics: Hertz normal force with E* and G* from E and nu; normal damping of EDEM/LIGGGHTS form
(2 sqrt(5/6) beta sqrt(S_n m*), beta from e); Mindlin tangential spring 8 G* a with history, tangential
damping with sqrt(S_t m*), Coulomb on the elastic normal force; velocity Verlet (nve/sphere).
LAMMPS 2022 has no coefficient-of-restitution damping: its "tsuji" damping has the same form
(alpha sqrt(m* 4/3 E* a)), so alpha is set to sqrt(5)|beta(e)| by choosing the restitution value its
polynomial maps to that alpha; the tangential damping factor is sqrt(S_t/S_n) = sqrt(4 G*/E*).
Walls are rigid in ours; LIGGGHTS gets a wall type with 1000 x the modulus; LAMMPS's wall/gran takes
the particle modulus scaled so that its wall E* equals ours (see wall_modulus_lammps).

Usage: race.py BUILD_DIR OUT_DIR [--repeats R] [--workloads A,C1000,C10000,C100000]
"""
import argparse, json, math, os, re, statistics, subprocess, sys, time

def tsuji_alpha(e):
    return 1.2728 - 4.2783*e + 11.087*e**2 - 22.348*e**3 + 27.467*e**4 - 18.022*e**5 + 4.8218*e**6

def lammps_restitution_for(alpha):
    lo, hi = 0.01, 0.99  # tsuji_alpha decreases on (0, 1)
    for _ in range(200):
        mid = 0.5*(lo + hi)
        if tsuji_alpha(mid) > alpha: lo = mid
        else: hi = mid
    return 0.5*(lo + hi)

def physics(side):
    e, E, nu = side["restitution"], side["young_modulus"], side["poisson_ratio"]
    beta = math.log(e)/math.sqrt(math.log(e)**2 + math.pi**2)
    G = E/(2*(1 + nu))
    Estar, Gstar = E/(2*(1 - nu**2)), G/(2*(2 - nu))
    return {"alpha": math.sqrt(5)*abs(beta), "e_lammps": lammps_restitution_for(math.sqrt(5)*abs(beta)),
            "xgammat": math.sqrt(4*Gstar/Estar)}

# LAMMPS 2022 fix wall/gran hertz/material: E* = E_wall/(2 (1 - nu)) (read off its source, and confirmed:
# a sphere resting on its wall under gravity settles at the overlap this E* gives, to 1e-10 m); ours rigid:
# E* = E/(1 - nu^2). Pass the E_wall that gives our E*.
def wall_modulus_lammps(E, nu):
    return 2*(1 - nu)*E/(1 - nu**2)

# The same observation in both peers: contacts (contact/atom summed, each pair counted twice) and
# kinetic energy (translational + rotational) every 100 steps; run_peer reads the line of step 100.
def observe(steps):
    return f"""compute cnt all contact/atom
compute csum all reduce sum c_cnt
compute rke all erotate/sphere
thermo_style custom step atoms ke c_rke c_csum
thermo_modify norm no
thermo 100
run {steps}
"""

def lammps_input(data, side, steps):
    p = physics(side)
    E, nu = side["young_modulus"], side["poisson_ratio"]
    law = lambda Emod, mu: (f"hertz/material {Emod:.10g} {p['e_lammps']:.10g} {nu} tangential mindlin NULL "
                            f"{p['xgammat']:.10g} {mu} damping tsuji")
    walls = []
    if side["workload"] == "A":
        walls.append(f"region ring cylinder z 0 0 {side['cylinder_radius']} 0 {side['cylinder_height']} side in open 1 open 2")
        walls.append(f"region base plane 0 0 0 0 0 1 side in")
        for r in ("ring", "base"):
            walls.append(f"fix w_{r} all wall/gran/region granular {law(wall_modulus_lammps(E, nu), side['friction_wall'])} region {r}")
    else:
        b = side["box_planes"]
        walls.append(f"region box block {b[0]} {b[1]} {b[2]} {b[3]} {b[4]} {b[5]} side in")
        walls.append(f"fix w_box all wall/gran/region granular {law(wall_modulus_lammps(E, nu), side['friction_wall'])} region box")
    grav = f"fix grav all gravity {side['gravity']} vector 0 0 -1" if side["gravity"] else ""
    return f"""units si
atom_style sphere
atom_modify map array
boundary f f f
newton off
comm_modify vel yes
read_data {data}
pair_style granular
pair_coeff * * {law(E, side['friction_particle'])}
{chr(10).join(walls)}
{grav}
fix integ all nve/sphere
timestep {side['dt']}
neighbor {side['skin']} bin
neigh_modify delay 0 every 1 check yes
{observe(steps)}"""

def liggghts_input(data, side, steps):
    E, nu, e = side["young_modulus"], side["poisson_ratio"], side["restitution"]
    mp, mw = side["friction_particle"], side["friction_wall"]
    walls = []
    if side["workload"] == "A":
        walls.append("fix w_base all wall/gran model hertz tangential history primitive type 2 zplane 0.0")
        walls.append(f"fix w_ring all wall/gran model hertz tangential history primitive type 2 zcylinder {side['cylinder_radius']} 0.0 0.0")
    else:
        b = side["box_planes"]
        for k, axis in enumerate("xyz"):
            walls.append(f"fix w_{axis}lo all wall/gran model hertz tangential history primitive type 2 {axis}plane {b[2*k]}")
            walls.append(f"fix w_{axis}hi all wall/gran model hertz tangential history primitive type 2 {axis}plane {b[2*k+1]}")
    grav = f"fix grav all gravity {side['gravity']} vector 0.0 0.0 -1.0" if side["gravity"] else ""
    return f"""atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
hard_particles yes
read_data {data}
neighbor {side['skin']} bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype {E} {1000*E}
fix m2 all property/global poissonsRatio peratomtype {nu} {nu}
fix m3 all property/global coefficientRestitution peratomtypepair 2 {e} {e} {e} {e}
fix m4 all property/global coefficientFriction peratomtypepair 2 {mp} {mw} {mw} {mw}
pair_style gran model hertz tangential history
pair_coeff * *
timestep {side['dt']}
{chr(10).join(walls)}
{grav}
fix integr all nve/sphere
{observe(steps)}"""

def run_peer(cmd, infile, workdir, n, steps):
    out = subprocess.run(cmd + ["-in", infile, "-log", "none", "-echo", "none"], cwd=workdir, capture_output=True,
                         text=True, errors="replace", env=dict(os.environ, OMP_NUM_THREADS="1"))
    text = out.stdout + out.stderr
    m = re.search(r"Loop time of ([0-9.eE+-]+) on 1 procs for (\d+) steps with (\d+) atoms", text)
    if out.returncode != 0 or not m:
        raise RuntimeError(f"{cmd[0]} failed (exit {out.returncode}):\n{text[-3000:]}")
    loop = float(m.group(1))
    row = None
    for line in text.splitlines():  # the thermo line of step 100
        f = line.split()
        if len(f) == 5 and f[0] == "100":
            row = [float(x) for x in f]
    if row is None:
        raise RuntimeError(f"{cmd[0]}: no thermo line at step 100:\n{text[-2000:]}")
    return {"loop_s": loop, "particle_steps_per_s": n*steps/loop, "contacts_at_100": row[4]/2,
            "ke_at_100_J": row[2] + row[3]}

def run_ours(build, workload, data, steps):
    out = subprocess.run([os.path.join(build, "race_ours"), "run", workload, data, str(steps)], capture_output=True,
                         text=True, check=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    r = json.loads(out.stdout)
    r["ke_at_100_J"] = r["ke_translational_at_100_J"] + r["ke_rotational_at_100_J"]
    return r

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("out")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--workloads", default="A,C1000,C10000,C100000")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    peers = {"liggghts": ["liggghts"], "lammps": ["lmp"]}
    results = {}
    for w in a.workloads.split(","):
        kind, n = w[0], int(w[1:] or 0)
        data = os.path.abspath(os.path.join(a.out, f"{w}.data"))
        subprocess.run([os.path.join(a.build, "race_ours"), "export", kind, str(n), data], check=True)
        side = json.load(open(data[:-5] + ".json"))
        n = side["particles"]
        steps = max(200, int(round(2e7/n/100))*100) if kind == "C" else 20000  # ~ 1-10 s per run
        steps = min(steps, 20000)
        for name, text in (("liggghts", liggghts_input(data, side, steps)), ("lammps", lammps_input(data, side, steps))):
            open(os.path.join(a.out, f"in.{w}.{name}"), "w").write(text)
        runs = {"ours": [], "liggghts": [], "lammps": []}
        for r in range(a.repeats):  # alternate, so that a slow spell of the machine hits every code
            runs["ours"].append(run_ours(a.build, kind, data, steps))
            for name, cmd in peers.items():
                runs[name].append(run_peer(cmd, f"in.{w}.{name}", a.out, n, steps))
            print(f"  {w} round {r+1}: " + ", ".join(f"{k} {v[-1]['particle_steps_per_s']:.3g}" for k, v in runs.items()),
                  flush=True)
        med = {k: statistics.median(x["particle_steps_per_s"] for x in v) for k, v in runs.items()}
        results[w] = {"particles": n, "steps": steps, "median_particle_steps_per_s": med,
                      "ratio_ours_over": {k: med["ours"]/med[k] for k in peers},
                      "physics_at_step_100": {k: {"contacts": v[0]["contacts_at_100"], "kinetic_energy_J": v[0]["ke_at_100_J"]}
                                              for k, v in runs.items()},
                      "runs": runs}
    meta = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "cpu": cpu_name(), "threads": 1,
            "commit": subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                                     cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip(),
            "liggghts": "Debian liggghts 3.8.0", "lammps": "Debian lammps 20220106",
            "physics": physics(side)}
    json.dump({"meta": meta, "results": results}, open(os.path.join(a.out, "race.json"), "w"), indent=2)
    print(table(meta, results))
    open(os.path.join(a.out, "race.md"), "w").write(table(meta, results) + "\n")

def cpu_name():
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return "?"

def table(meta, results):
    s = [f"Peer race, {meta['date']}, {meta['cpu']}, 1 thread each, commit {meta['commit']} "
         f"({meta['liggghts']}, {meta['lammps']}); medians of particle-steps/s",
         "", "| workload | particles | steps | ours | LIGGGHTS | LAMMPS | ours/LIGGGHTS | ours/LAMMPS | "
         "contacts at step 100 (ours / LIGGGHTS / LAMMPS) | kinetic energy at step 100 [J] (ours / LIGGGHTS / LAMMPS) |",
         "|---|---|---|---|---|---|---|---|---|---|"]
    for w, r in results.items():
        m, p = r["median_particle_steps_per_s"], r["physics_at_step_100"]
        s.append(f"| {w} | {r['particles']} | {r['steps']} | {m['ours']:.3g} | {m['liggghts']:.3g} | {m['lammps']:.3g} | "
                 f"{r['ratio_ours_over']['liggghts']:.2f} | {r['ratio_ours_over']['lammps']:.2f} | "
                 f"{p['ours']['contacts']:.0f} / {p['liggghts']['contacts']:.0f} / {p['lammps']['contacts']:.0f} | "
                 f"{p['ours']['kinetic_energy_J']:.4g} / {p['liggghts']['kinetic_energy_J']:.4g} / {p['lammps']['kinetic_energy_J']:.4g} |")
    return "\n".join(s)

if __name__ == "__main__":
    main()
