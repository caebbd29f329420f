#!/usr/bin/env python3
"""graspwell's FE rod (docs/model.md section 11.1) against the MuJoCo oracle.

Run by hand, not in CI (minutes of simulation):

    pip install mujoco numpy
    cargo build --release
    python3 validation/run.py                 # every case, results in validation/results.json
    python3 validation/run.py --cases A,B     # a subset
    python3 validation/run.py --report        # reprint validation/results.md from results.json
    python3 validation/run.py --reuse-oracle  # graspwell only, the oracle's numbers from results.json

Every case runs graspwell twice: contacts at material points (`rolling = false`, the
model of docs/model.md section 1.4) and pads rolling on the rod (`rolling = true`,
section 11.4); a rigid rod is then given as a rigid cylinder shape along W's x, since
rolling needs the surface's curvature.

For every case below, it designs the hand for the layout with the oracle's own
design_hand.py (../shared/oracles/mujoco, used from there), runs the oracle (a
quasi-static MuJoCo simulation of the compliant hand holding a rigid or discretised
Euler-Bernoulli rod, the load ramped slowly), writes the same grasp as a graspwell hand
and scenario (model = "fe", the oracle's URDF, gains, tip radius, squeeze and mu, the
oracle's contact configuration as the IK start) and runs `graspwell evaluate --json` on
it. Results: validation/results.json (both sides, every number) and
validation/results.md (the comparison table).

Modelling correspondences and the differences that remain:
- hand: the oracle's URDF; k_p = 700 / 250 / 250 N m/rad; tip sphere radius 8 mm at
  (0, 0, 0.045) of the distal link; the contact is MuJoCo's soft contact (about 2e8 N/m
  normal, README of the oracle), entered as a pad compliance of 5e-9 m/N normal, none
  tangential (NoSlip makes the simulated contact stick);
- rod: the oracle's rod is rigid axially and flexible in bending (E I / h hinges,
  h = 10 mm, 0.25 % stiffer than Euler-Bernoulli) and, with --torsion 1 (used here),
  in torsion (G J / h, nu = 0.33); graspwell's rod adds the axial compliance (1e-8 m/N,
  negligible against the hand's 1e-5);
- the oracle's fingertips roll on the rod; graspwell's contact sticks at one material
  point of the pad (docs/model.md section 1.4) unless `rolling = true` (section 11.4),
  the second graspwell column.
"""

import argparse
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
# The oracle, used from the project's shared folder (../shared from the repository root;
# override with GRASPWELL_ORACLE, e.g. from a git worktree elsewhere).
ORACLE = os.environ.get("GRASPWELL_ORACLE") or os.path.normpath(
    os.path.join(ROOT, "..", "shared", "oracles", "mujoco"))
GRASPWELL = os.path.join(ROOT, "target", "release", "graspwell")
WORK = os.path.join(HERE, "work")  # generated files (git-ignored)

S = math.sqrt(0.5)

# The cases: layouts, diameters, E, squeeze, mu and directions of our own design.
# Contact x must be multiples of the oracle's 10 mm segments; side -1: the finger is on
# the -y side and pushes +y. The squeeze must be internal (force and moment balance).
CASES = {
    # The oracle's example layout: 12 mm rod, 16 / 8 / 8 N, mu 0.4, three stiffnesses.
    "A": {
        "beam_diameter": 0.012, "mu": 0.4,
        "contacts": [
            {"name": "C1", "x": 0.0, "side": -1, "squeeze": 16.0},
            {"name": "C2", "x": -0.08, "side": 1, "squeeze": 8.0, "base_dx": 0.012},
            {"name": "C3", "x": 0.08, "side": 1, "squeeze": 8.0, "base_dx": -0.012},
        ],
        "cases": [{"label": "rigid", "E": None}, {"label": "E=69GPa", "E": 69e9},
                  {"label": "E=15GPa", "E": 15e9}],
        "directions": [[1, 0, 0], [0, 0, -1], [-S, 0, -S], [0, 0, 1]],
        "direction_labels": ["(1,0,0)", "(0,0,-1)", "(-s,0,-s)", "(0,0,1)"],
    },
    # Asymmetric three-point layout on a 10 mm rod, load off O, mu 0.6.
    "B": {
        "beam_diameter": 0.010, "mu": 0.6,
        "contacts": [
            {"name": "C1", "x": 0.02, "side": -1, "squeeze": 12.0},
            {"name": "C2", "x": -0.07, "side": 1, "squeeze": 12.0 * 0.08 / 0.17,
             "base_dx": 0.012},
            {"name": "C3", "x": 0.10, "side": 1, "squeeze": 12.0 * 0.09 / 0.17,
             "base_dx": -0.012},
        ],
        "cases": [{"label": "rigid", "E": None}, {"label": "E=20GPa", "E": 20e9}],
        "directions": [[0, 0, -1], [S, 0, S], [-1, 0, 0]],
        "direction_labels": ["(0,0,-1)", "(s,0,s)", "(-1,0,0)"],
    },
    # Four contacts, two on each side, 10 mm rod, 15 GPa.
    "C": {
        "beam_diameter": 0.010, "mu": 0.5,
        "contacts": [
            {"name": "C1", "x": -0.03, "side": -1, "squeeze": 8.0, "base_dx": -0.005},
            {"name": "C2", "x": 0.03, "side": -1, "squeeze": 8.0, "base_dx": 0.005},
            {"name": "C3", "x": -0.09, "side": 1, "squeeze": 8.0, "base_dx": 0.012},
            {"name": "C4", "x": 0.09, "side": 1, "squeeze": 8.0, "base_dx": -0.012},
        ],
        "cases": [{"label": "rigid", "E": None}, {"label": "E=15GPa", "E": 15e9}],
        "directions": [[0, 0, -1], [1, 0, 0]],
        "direction_labels": ["(0,0,-1)", "(1,0,0)"],
    },
    # Layout A, harder squeeze (24 / 12 / 12 N), mu 0.3, 40 GPa.
    "D": {
        "beam_diameter": 0.012, "mu": 0.3,
        "contacts": [
            {"name": "C1", "x": 0.0, "side": -1, "squeeze": 24.0},
            {"name": "C2", "x": -0.08, "side": 1, "squeeze": 12.0, "base_dx": 0.012},
            {"name": "C3", "x": 0.08, "side": 1, "squeeze": 12.0, "base_dx": -0.012},
        ],
        "cases": [{"label": "E=40GPa", "E": 40e9}],
        "directions": [[0, 0, -1], [-S, 0, -S]],
        "direction_labels": ["(0,0,-1)", "(-s,0,-s)"],
    },
}

KP = [700.0, 250.0, 250.0]
TIP = [0.0, 0.0, 0.045]
TIP_RADIUS = 0.008
CONTACT_COMPLIANCE = 5e-9  # m/N, MuJoCo's soft contact (~2e8 N/m)
POISSON = 0.33


def design(name, spec):
    """Hand and oracle scenario for a case: (folder, oracle scenario JSON path)."""
    out = os.path.join(WORK, name)
    os.makedirs(out, exist_ok=True)
    full = dict(spec, name=f"case_{name}")
    spec_path = os.path.join(out, "spec.json")
    with open(spec_path, "w") as fh:
        json.dump(full, fh, indent=1)
    subprocess.run([sys.executable, os.path.join(ORACLE, "design_hand.py"), "layout", spec_path,
                    "--out", out], check=True, stdout=subprocess.DEVNULL)
    return out, os.path.join(out, f"case_{name}.json")


def run_oracle(out, scenario, nproc):
    res = os.path.join(out, "oracle_results.json")
    cmd = [sys.executable, os.path.join(ORACLE, "oracle.py"), scenario, "--only", "table",
           "--torsion", "1", "--out", res]
    if nproc:
        cmd += ["--nproc", str(nproc)]
    print("  $ python3", " ".join(os.path.relpath(c, ROOT) for c in cmd[1:] if c) , flush=True)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(res) as fh:
        return json.load(fh), cmd


def graspwell_files(out, sc, case, elements, model="fe", rolling=False):
    """graspwell hand and scenario for one object case of the oracle scenario
    (`rolling`: the pads roll, docs/model.md 11.4)."""
    fingers = sc["hand"]["fingers"]
    hand = [f'name = "{sc["name"]}_hand"', f'urdf = "{sc["hand"]["urdf"]}"', ""]
    for f in fingers:
        hand += [
            "[[finger]]",
            f'name = "{f["name"]}"',
            'base = "palm"',
            f'tip = "{f["fingertip_body"]}"',
            f"tip_offset = {TIP}",
            f"pad_radius = {TIP_RADIUS}",
            f"pad_compliance = {{ normal = {CONTACT_COMPLIANCE}, tangential = 0.0 }}",
            f"kp = {[j['k_p'] for j in f['joints']]}",
            f"mu = {sc['friction']['mu']}",
            "",
        ]
    with open(os.path.join(out, "hand.toml"), "w") as fh:
        fh.write("\n".join(hand))
    ob = sc["object"]
    contacts = sc["contacts"]
    fmax = max(c["squeeze_force"] for c in contacts)
    pattern = []
    for c in contacts:
        pattern += [0.0, 0.0, c["squeeze_force"] / fmax]
    q0 = [q for f in fingers for q in f["q_contact"]]
    rigid = case["E"] is None
    # A rigid rod that rolls needs its surface: a cylinder, whose axis is O's z, turned
    # onto W's x by rpy = (0, pi/2, 0), so that p_O = R_WO^T p_W = (-z, y, x).
    shaped = rigid and rolling
    to_o = (lambda v: [-float(v[2]), float(v[1]), float(v[0])]) if shaped else (
        lambda v: [float(x) for x in v])
    lines = ['hand = "hand.toml"', "", "[object]"]
    if shaped:
        lines += ['kind = "rigid"', 'shape = "cylinder"', f"radius = {ob['diameter'] / 2}",
                  f"height = {ob['length']}", f"rpy = [0.0, {math.pi / 2}, 0.0]"]
    elif rigid:
        lines += ['kind = "rigid"']
    else:
        lines += [
            'kind = "beam"',
            f"length = {ob['length']}",
            f"diameter = {ob['diameter']}",
            f"young_modulus = {case['E']}",
        ]
        if model == "fe":
            lines += ['model = "fe"', f"elements = {elements}", f"poisson_ratio = {POISSON}"]
        else:
            lines += ['model = "paper"']
    for c in contacts:
        lines += ["", "[[contact]]", f'finger = "{c["finger"]}"']
        if rigid:
            lines += [f"point = {to_o(c['point'])}", f"normal = {to_o(c['normal'])}"]
        else:
            side = "+y" if c["point"][1] > 0 else "-y"
            lines += [f"x = {c['point'][0]}", f'side = "{side}"']
    lines += ["", "[squeeze]", f"lambda = {fmax}", f"pattern = {pattern}", "steps = 20",
              "", "[analysis]", 'mode = "continuation"', "alpha_cap = 1000.0",
              "alpha_tolerance = 1e-7", f"q_start = {q0}", f"rolling = {str(rolling).lower()}"]
    dist = sc["disturbance"]
    for d, label in zip(dist["directions"], dist["direction_labels"]):
        n = math.sqrt(sum(v * v for v in d))
        lines += ["", "[[direction]]", f'name = "{label}"', f"force = {[v / n for v in d]}"]
    tag = (case["label"].replace("=", "_") + ("_paper" if model == "paper" else "")
           + ("_rolling" if rolling else ""))
    path = os.path.join(out, f"graspwell_{tag}.toml")
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return path


def run_graspwell(path):
    cmd = [GRASPWELL, "evaluate", "--json", path]
    r = subprocess.run(cmd, check=True, capture_output=True, text=True)
    d = json.loads(r.stdout)
    return [row[0] for row in d["cells"]], cmd


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--nproc", type=int, default=2)
    ap.add_argument("--elements", type=int, default=16)
    ap.add_argument("--report", action="store_true", help="only rewrite results.md")
    ap.add_argument("--reuse-oracle", action="store_true",
                    help="take the oracle's numbers from results.json instead of simulating")
    a = ap.parse_args()
    res_path = os.path.join(HERE, "results.json")
    if a.report:
        with open(res_path) as fh:
            write_report(json.load(fh))
        return
    results = {"rows": [], "cases": {}}
    if os.path.exists(res_path):
        with open(res_path) as fh:
            results = json.load(fh)
    for name in a.cases.split(","):
        spec = CASES[name]
        print(f"case {name}", flush=True)
        out, scenario = design(name, spec)
        with open(scenario) as fh:
            sc = json.load(fh)
        if a.reuse_oracle:
            # The simulation is deterministic: its numbers of the last full run.
            by = {f"{r['object']} | {r['direction']}": {
                "alpha_max": r["oracle_alpha_max"], "mode": r["oracle_mode"],
                "failing_contact": r["oracle_failing_contact"],
                "N_at_failure": r["oracle_N_at_failure"]}
                for r in results["rows"] if r["case"] == name}
        else:
            oracle, ocmd = run_oracle(out, scenario, a.nproc)
            results["cases"][name] = {
                "spec": spec,
                "oracle_command": "python3 " + " ".join(
                    os.path.relpath(c, ROOT) if os.path.isabs(c) else c for c in ocmd[1:]),
            }
            by = {t["label"]: t for t in oracle["table"]}
        results["rows"] = [r for r in results["rows"] if r["case"] != name]
        for case in sc["object"]["cases"]:
            gpath = graspwell_files(out, sc, case, a.elements)
            cells, gcmd = run_graspwell(gpath)
            rolled, rcmd = run_graspwell(
                graspwell_files(out, sc, case, a.elements, rolling=True))
            # The paper's beam model (section 3.3) on the same grasp, where its layout
            # rule (three contacts, two against one) holds.
            paper = None
            if case["E"] is not None and len(sc["contacts"]) == 3:
                paper, _ = run_graspwell(graspwell_files(out, sc, case, a.elements, "paper"))
            for k, label in enumerate(sc["disturbance"]["direction_labels"]):
                t = by.get(f"{case['label']} | {label}")
                g = cells[k]
                row = {
                    "case": name, "object": case["label"], "direction": label,
                    "oracle_alpha_max": t and t["alpha_max"],
                    "oracle_mode": t and t["mode"],
                    "oracle_failing_contact": t and t["failing_contact"],
                    "oracle_N_at_failure": t and t.get("N_at_failure"),
                    "graspwell_alpha_max": g["alpha_max"],
                    "graspwell_binding": g["binding_label"],
                    "graspwell_fz_at_limit": [f[2] for f in g["limit"]["f_c"]],
                    "graspwell_command": " ".join(os.path.relpath(c, ROOT) if os.path.isabs(c)
                                                  else c for c in gcmd),
                }
                rg = rolled[k]
                row["graspwell_rolling_alpha_max"] = rg["alpha_max"]
                row["graspwell_rolling_binding"] = rg["binding_label"]
                row["graspwell_rolling_command"] = " ".join(
                    os.path.relpath(c, ROOT) if os.path.isabs(c) else c for c in rcmd)
                if t:
                    row["diff_percent"] = 100.0 * (g["alpha_max"] - t["alpha_max"]) / t["alpha_max"]
                    row["rolling_diff_percent"] = (
                        100.0 * (rg["alpha_max"] - t["alpha_max"]) / t["alpha_max"])
                if paper and t:
                    row["paper_model_alpha_max"] = paper[k]["alpha_max"]
                    row["paper_model_diff_percent"] = (
                        100.0 * (paper[k]["alpha_max"] - t["alpha_max"]) / t["alpha_max"])
                results["rows"].append(row)
                print(f"  {case['label']:9} {label:10} oracle {row['oracle_alpha_max']:.4f}  "
                      f"graspwell {g['alpha_max']:.4f}  {row.get('diff_percent', float('nan')):+.2f} %"
                      f"  rolling {rg['alpha_max']:.4f}  "
                      f"{row.get('rolling_diff_percent', float('nan')):+.2f} %", flush=True)
        with open(res_path, "w") as fh:
            json.dump(results, fh, indent=1)
    write_report(results)


def write_report(results):
    lines = ["| case | object | direction | oracle alpha_max (N) | oracle fails at | graspwell FE (N) | graspwell binding | FE difference | FE rolling (N) | rolling difference | paper model (N) | paper difference |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in results["rows"]:
        pm = r.get("paper_model_alpha_max")
        pm = (f"{pm:.4f} | {r['paper_model_diff_percent']:+.2f} %" if pm is not None
              else "- | -")
        lines.append(
            f"| {r['case']} | {r['object']} | {r['direction']} | {r['oracle_alpha_max']:.4f} | "
            f"{r['oracle_failing_contact']} ({r['oracle_mode']}) | {r['graspwell_alpha_max']:.4f} | "
            f"{r['graspwell_binding']} | {r.get('diff_percent', float('nan')):+.2f} % | "
            f"{r.get('graspwell_rolling_alpha_max', float('nan')):.4f} | "
            f"{r.get('rolling_diff_percent', float('nan')):+.2f} % | {pm} |")
    with open(os.path.join(HERE, "results_table.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
