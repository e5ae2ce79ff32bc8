#!/usr/bin/env python3
"""How legible a still is (docs/rendering.md "The studio"): the share of its pixels clipped (a
channel at 254 or more) and the mean luminance step across the subject's silhouette (the mean of
a ring just inside the subject mask against a ring just outside it, 8-bit sRGB luminance).

  scripts/legibility.py view.png view.exr          # the PNG's pixels, the EXR's subject mask
  scripts/legibility.py --render BINARY MODEL      # renders both (studio, the issue's camera)
  scripts/legibility.py --stats view.png           # per-channel mean and percentiles

Needs oiiotool (OpenImageIO's command line, which the build already depends on)."""
import argparse
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from netpbm import read_netpbm  # noqa: E402

RING = 3  # pixels either side of the silhouette


def load(png, exr=None):
    tmp = tempfile.mkdtemp()
    rgb_path = os.path.join(tmp, 'rgb.ppm')
    subprocess.run(['oiiotool', png, '--ch', 'R,G,B', '-d', 'uint8', '-o', rgb_path], check=True)
    _, width, height, rgb = read_netpbm(rgb_path)
    mask = None
    if exr:
        mask_path = os.path.join(tmp, 'mask.pgm')
        subprocess.run(['oiiotool', exr, '--ch', 'subject', '-d', 'uint8', '-o', mask_path],
                       check=True)
        _, _, _, m = read_netpbm(mask_path)
        mask = [v > 0 for v in m]
    return width, height, rgb, mask


def luminance(rgb, p):
    return 0.2126 * rgb[3 * p] + 0.7152 * rgb[3 * p + 1] + 0.0722 * rgb[3 * p + 2]


def clipped_fraction(width, height, rgb):
    n = width * height
    return sum(1 for p in range(n) if max(rgb[3 * p:3 * p + 3]) >= 254) / n


def silhouette_step(width, height, rgb, mask):
    """Mean luminance inside minus outside, over the pixels within RING of the other side."""
    def near_other(x, y):
        inside = mask[y * width + x]
        for dy in range(-RING, RING + 1):
            for dx in range(-RING, RING + 1):
                xx, yy = x + dx, y + dy
                if 0 <= xx < width and 0 <= yy < height and mask[yy * width + xx] != inside:
                    return True
        return False
    inner, outer = [], []
    for y in range(height):
        for x in range(width):
            if near_other(x, y):
                (inner if mask[y * width + x] else outer).append(luminance(rgb, y * width + x))
    if not inner or not outer:
        return 0.0
    return sum(inner) / len(inner) - sum(outer) / len(outer)


def percentile(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(q / 100.0 * len(values)))]


def stats(width, height, rgb):
    n = width * height
    for name, c in (('R', 0), ('G', 1), ('B', 2)):
        v = rgb[c::3]
        print(f'{name}: mean {sum(v) / n:6.1f}  p5 {percentile(v, 5):3d}  p50 {percentile(v, 50):3d}'
              f'  p95 {percentile(v, 95):3d}')
    lum = [luminance(rgb, p) for p in range(n)]
    print(f'Y: mean {sum(lum) / n:6.1f}  p5 {percentile(lum, 5):5.1f}  p50 {percentile(lum, 50):5.1f}'
          f'  p95 {percentile(lum, 95):5.1f}')


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('files', nargs='*')
    parser.add_argument('--render', nargs=2, metavar=('BINARY', 'MODEL'))
    parser.add_argument('--camera', default='30,auto,auto,20')
    parser.add_argument('--size', default='640x360')
    parser.add_argument('--stats', action='store_true')
    args = parser.parse_args()
    if args.render:
        binary, model = args.render
        out = tempfile.mkdtemp()
        for ext in ('png', 'exr'):
            subprocess.run([binary, 'still', '--model', model, '--environment', 'studio',
                            '--camera', args.camera, '--size', args.size, '-q',
                            '-o', os.path.join(out, 'view.' + ext)], check=True)
        args.files = [os.path.join(out, 'view.png'), os.path.join(out, 'view.exr')]
    if args.stats:
        width, height, rgb, _ = load(args.files[0])
        stats(width, height, rgb)
        return 0
    if len(args.files) != 2:
        parser.error('give a PNG and its EXR, or --render BINARY MODEL')
    width, height, rgb, mask = load(*args.files)
    print(f'clipped {100.0 * clipped_fraction(width, height, rgb):.2f}% of the frame')
    print(f'silhouette step {silhouette_step(width, height, rgb, mask):+.1f} of 255 '
          f'(inside minus outside, rings of {RING} px)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
