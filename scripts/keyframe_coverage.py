#!/usr/bin/env python3
"""Measures how a planned path frames its subject (BENCHMARKS.md "Long subjects"): renders
each keyframe as an EXR still (`flypath still --keyframe`) and reads its `subject` channel
for the share of the frame the subject covers, where its top edge sits (top/H) and whether it
touches the frame's top or bottom edge. Needs oiiotool (OpenImageIO) to read the EXR.

usage: keyframe_coverage.py PATH.json [--flypath BIN] [--size 640x360] [--work DIR]
                            [--sheet SHEET.png]

--sheet also renders each keyframe as a small PNG and tiles them 4 wide into SHEET.png.
Prints one line per keyframe and a summary line.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from netpbm import read_netpbm  # noqa: E402


def measure(pgm):
    kind, width, height, pixels = read_netpbm(pgm)
    if kind != b"P5":
        sys.exit(f"{pgm}: not a grey PGM")
    rows = [r for r in range(height) if max(pixels[r * width : (r + 1) * width]) >= 128]
    covered = sum(1 for p in pixels if p >= 128)
    return {
        "coverage": covered / (width * height),
        "top": rows[0] / height if rows else None,
        "touches": bool(rows) and (rows[0] == 0 or rows[-1] == height - 1),
    }


def run(command):
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("path")
    parser.add_argument("--flypath", default="build/flypath")
    parser.add_argument("--size", default="640x360")
    parser.add_argument("--work")
    parser.add_argument("--sheet")
    args = parser.parse_args()
    keyframes = len(json.load(open(args.path))["keyframes"])
    work = args.work or tempfile.mkdtemp(prefix="coverage_")
    os.makedirs(work, exist_ok=True)
    results, thumbnails = [], []
    for k in range(keyframes):
        exr, pgm = os.path.join(work, f"k{k:02d}.exr"), os.path.join(work, f"k{k:02d}.pgm")
        run([args.flypath, "still", "--keyframe", f"{args.path}:{k}", "-o", exr,
             "--size", args.size, "--spp", "1", "--quiet"])
        run(["oiiotool", exr, "--ch", "subject", "-d", "uint8", "-o", pgm])
        result = measure(pgm)
        results.append(result)
        top = "-" if result["top"] is None else f"{result['top']:.3f}"
        print(f"keyframe {k:2d}: coverage {100 * result['coverage']:5.1f}%  top/H {top}"
              f"  touches top/bottom: {'yes' if result['touches'] else 'no'}")
        if args.sheet:
            png = os.path.join(work, f"k{k:02d}.png")
            run([args.flypath, "still", "--keyframe", f"{args.path}:{k}", "-o", png,
                 "--size", "240x135", "--spp", "4", "--quiet"])
            thumbnails.append(png)
    coverage = [r["coverage"] for r in results]
    tops = [abs(r["top"] - 1.0 / 3.0) for r in results if r["top"] is not None]
    print(f"median {100 * statistics.median(coverage):.1f}%  min {100 * min(coverage):.1f}%"
          f"  mean |top/H - 1/3| {statistics.mean(tops) if tops else float('nan'):.3f}"
          f"  touching top/bottom {sum(r['touches'] for r in results)} of {len(results)}")
    if args.sheet:
        columns = 4
        rows = (len(thumbnails) + columns - 1) // columns
        run(["oiiotool", *thumbnails, "--mosaic:pad=2", f"{columns}x{rows}", "-d", "uint8",
             "-o", args.sheet])


if __name__ == "__main__":
    main()
