#!/usr/bin/env python3
"""How far the pads roll in the MuJoCo oracle (issue 11, item 2; docs/model.md 11.4).

graspwell keeps each contact at one material point of the pad and of the object
(docs/model.md 1.4). The oracle does not: its spherical tips roll on the rod as the
sections and the fingertips turn. This probe runs one (case, object, direction) of
validation/run.py in the oracle, recording at the start of the ramp and at the failure
(the first sample at or beyond the force criterion's alpha_max) where each contact point
sits on the object's segment and on the fingertip, in those bodies' own frames, and
the rotation of each segment and fingertip in between. The motion of the contact point
on the bodies is the rolling (the relative sliding of the material points stays below
5e-8 m by the oracle's README).

    python3 validation/rolling_probe.py C E=15GPa 0      # case, object label, direction index

Needs mujoco and numpy (a venv outside the repository) and the oracle in
../shared/oracles/mujoco (or GRASPWELL_ORACLE).
"""
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import run  # noqa: E402  (the case definitions and the hand design)

sys.path.insert(0, run.ORACLE)
import oracle  # noqa: E402


def frames(g):
    """Per finger: (contact point in W, in the segment's frame, in the tip's frame,
    segment rotation, tip rotation, inward normal in W)."""
    out = []
    for fi, s in zip(g.fi, g.finger_state()):
        p = s["pos"]
        xt, rt = g.body_pose(fi["tip_bid"])
        ob = int(g.m.geom_bodyid[s["og"]])
        xo, ro = g.body_pose(ob)
        out.append(dict(p=p.copy(), po=ro.T @ (p - xo), pt=rt.T @ (p - xt), ro=ro, rt=rt,
                        n=np.asarray(s["normal"], float), N=s["N"]))
    return out


def rotation_angle(a, b):
    r = a.T @ b
    return float(np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1)))


def main():
    case, label, d = sys.argv[1], sys.argv[2], int(sys.argv[3])
    out, scenario = run.design(case, run.CASES[case])
    with open(scenario) as fh:
        sc_json = json.load(fh)
    e = next(c["E"] for c in sc_json["object"]["cases"] if c["label"] == label)
    sc = oracle.load_scenario(scenario)
    direction = sc_json["disturbance"]["directions"][d]
    # The oracle's alpha_max of this run, from validation/results.json (run.py).
    with open(os.path.join(HERE, "results.json")) as fh:
        table = json.load(fh)["rows"]
    amax = next(r["oracle_alpha_max"] for r in table if r["case"] == case
                and r["object"] == label
                and r["direction"] == sc_json["disturbance"]["direction_labels"][d])
    # The oracle's ramp, stopped at the failure load.
    g2 = oracle.Grasp(sc, E=e, opt={"torsion": 1})
    g2.preload()
    s0 = frames(g2)
    dvec = np.asarray(direction, float) / np.linalg.norm(direction)
    rate, nsub, dt = g2.opt["ramp_rate"], g2.opt["n_sub"], g2.m.opt.timestep
    alpha = 0.0
    while alpha + rate * nsub * dt <= amax:
        alpha += rate * nsub * dt
        g2.d.xfrc_applied[g2.root_id, :3] = alpha * dvec
        oracle.mujoco.mj_step(g2.m, g2.d, nstep=nsub)
    s1 = frames(g2)
    rows = []
    for k, (a, b) in enumerate(zip(s0, s1)):
        rows.append(dict(
            contact=g2.fi[k]["c"]["name"],
            x0=float(a["p"][0]),
            on_object_m=(b["po"] - a["po"]).tolist(),
            on_tip_m=(b["pt"] - a["pt"]).tolist(),
            segment_rotation_rad=rotation_angle(a["ro"], b["ro"]),
            tip_rotation_rad=rotation_angle(a["rt"], b["rt"]),
            relative_rotation_rad=rotation_angle(a["ro"].T @ a["rt"], b["ro"].T @ b["rt"]),
            N0=a["N"], N1=b["N"],
        ))
    result = dict(case=case, object=label, direction=direction, alpha_max=amax,
                  alpha_probe=alpha, contacts=rows)
    print(json.dumps(result, indent=1))
    with open(os.path.join(out, f"rolling_{label.replace('=', '_')}_{d}.json"), "w") as fh:
        json.dump(result, fh, indent=1)


if __name__ == "__main__":
    main()
