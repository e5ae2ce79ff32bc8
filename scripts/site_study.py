#!/usr/bin/env python3
"""The criteria comparison on a two-subject site beside the one-subject wreck (BENCHMARKS.md,
"Several subjects"). Plans scenes/site/scene.json (the wreck and a crate 15 units from it) over
several seeds in three variants and prints a Markdown table:

  - paper: the paper's largest-shape rule (the contour detector, no coverage term, the point
    asked of no keyframe),
  - union: the mask detector on the union of the subjects, no coverage term, no point asked,
  - flypath: the defaults (coverage term and the crate-lid point of interest),

and the built-in one-subject scene with the same seeds for reference.

Usage: scripts/site_study.py [--flypath build/flypath] [--seeds 5]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SEEN = 0.005  # evaluation.subject_seen_fraction's default


def variant(scene, name):
    scene = json.loads(json.dumps(scene))
    for subject in scene.get("subjects", []):
        subject["model"] = os.path.join(ROOT, "scenes", "site", subject["model"])
    evaluation = scene.setdefault("evaluation", {})
    if name in ("paper", "union"):
        evaluation["coverage_weight"] = 0.0
        # Still scored (so the table can count it), but asked of no keyframe: no aiming, no bonus.
        for point in scene.get("points_of_interest", []):
            point["min_keyframes"] = 0
    if name == "paper":
        evaluation["subject_detector"] = "contour"
    return scene


def plan(flypath, scene_file, seed, out):
    subprocess.run([flypath, "plan", scene_file, "--seed", str(seed), "-o", out, "--quiet"],
                   check=True)
    with open(out) as f:
        return json.load(f)


def summarize(paths):
    keys = [k for p in paths for k in p["keyframes"]]
    per_path = len(paths[0]["keyframes"])
    row = {
        "thirds": sum(k["thirds_error"] for k in keys) / len(keys),
        "weight": sum(k["weight"] for k in keys) / len(keys),
    }
    subjects = [len(k.get("subjects", [])) for k in keys]
    if max(subjects) > 1:
        row["all_seen"] = sum(all(s["pixels_fraction"] >= SEEN for s in k["subjects"])
                              for k in keys) / len(paths)
        row["crate_seen"] = sum(k["subjects"][1]["pixels_fraction"] >= SEEN for k in keys) / len(paths)
        row["crate_share"] = sum(k["subjects"][1]["pixels_fraction"] for k in keys) / len(keys)
    # The lid, scored the same way in every variant (the others ask it of no keyframe).
    row["lid"] = sum(any(q["framed"] for q in k.get("points_of_interest", [])) for k in keys) / len(paths)
    row["keyframes"] = per_path
    return row


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--flypath", default=os.path.join(ROOT, "build", "flypath"))
    parser.add_argument("--seeds", type=int, default=5)
    args = parser.parse_args()
    with open(os.path.join(ROOT, "scenes", "site", "scene.json")) as f:
        site = json.load(f)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in ("paper", "union", "flypath"):
            scene_file = os.path.join(tmp, name + ".json")
            with open(scene_file, "w") as f:
                json.dump(variant(site, name), f)
            paths = [plan(args.flypath, scene_file, seed, os.path.join(tmp, f"{name}{seed}.json"))
                     for seed in range(1, args.seeds + 1)]
            rows.append(("site, " + name, summarize(paths)))
        wreck = os.path.join(ROOT, "scenes", "shipwreck", "scene.json")
        paths = [plan(args.flypath, wreck, seed, os.path.join(tmp, f"wreck{seed}.json"))
                 for seed in range(1, args.seeds + 1)]
        rows.append(("wreck alone (built-in)", summarize(paths)))
    print(f"| scene, criterion | keyframes with both subjects seen | with the crate seen | "
          f"crate share of the frame | lid framed | thirds error | combo weight |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name, row in rows:
        both = f"{row['all_seen']:.1f} of {row['keyframes']}" if "all_seen" in row else "-"
        crate = f"{row['crate_seen']:.1f}" if "crate_seen" in row else "-"
        share = f"{100 * row['crate_share']:.2f}%" if "crate_share" in row else "-"
        lid = f"{row['lid']:.1f}" if "all_seen" in row else "-"
        print(f"| {name} | {both} | {crate} | {share} | {lid} | {row['thirds']:.4f} | "
              f"{row['weight']:.4f} |")
    print(f"\n(mean over seeds 1-{args.seeds}, per path of {rows[0][1]['keyframes']} keyframes)")


if __name__ == "__main__":
    sys.exit(main())
