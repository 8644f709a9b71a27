#!/usr/bin/env python3
"""Numbers from Radiance pictures, read through real pvalue (so any
renderer's picture counts the same way):

  pictcmp.py blocks REF.hdr TEST.hdr [N]   relative RMS of luminance over
                                           N x N pixel blocks (default 8)
  pictcmp.py fisheye PIC.hdr               illuminance (lux) from a -vth
                                           180 x 180 degree radiance picture

Block RMS: each picture is cut into N x N blocks (a partial last row or
column of blocks is dropped), each block's mean luminance compared,
sqrt(mean((test/ref - 1)^2)) over the blocks. Fisheye: a hemispherical
fisheye is the orthographic projection of the hemisphere, so the sum of
L cos(theta) d(omega) is the sum of the pixels' radiance times their area
in the unit disc, (2/W)(2/H), over the pixels whose centre is inside."""
import math, os, subprocess, sys

def pixels(path):
    """(width, height, brightness per pixel, top row first)."""
    out = subprocess.run(["pvalue", "-h", "-b", "-d", "-o", path],
                         check=True, capture_output=True, text=True).stdout.split("\n")
    res = out[0].split()
    h, w = int(res[1]), int(res[3])
    vals = [float(l) for l in out[1:] if l.strip()]
    assert len(vals) == w * h, (path, len(vals), w, h)
    return w, h, vals

def blocks(ref, test, n=8):
    w, h, a = pixels(ref)
    w2, h2, b = pixels(test)
    assert (w, h) == (w2, h2), f"sizes differ: {w}x{h} against {w2}x{h2}"
    errs = []
    for by in range(h // n):
        for bx in range(w // n):
            sa = sb = 0.0
            for y in range(by * n, by * n + n):
                for x in range(bx * n, bx * n + n):
                    sa += a[y * w + x]
                    sb += b[y * w + x]
            if sa > 0:
                errs.append(sb / sa - 1.0)
    rms = math.sqrt(sum(e * e for e in errs) / len(errs))
    mean = sum(errs) / len(errs)
    return rms, mean, len(errs)

def fisheye(path):
    w, h, v = pixels(path)
    s = 0.0
    for row in range(h):
        y = 1.0 - (row + 0.5) / h
        for col in range(w):
            x = (col + 0.5) / w
            if (x - 0.5) ** 2 + (y - 0.5) ** 2 <= 0.25:
                s += v[row * w + col]
    return 179.0 * s * (2.0 / w) * (2.0 / h)

if __name__ == "__main__":
    if sys.argv[1] == "blocks":
        n = int(sys.argv[4]) if len(sys.argv) > 4 else 8
        rms, mean, k = blocks(sys.argv[2], sys.argv[3], n)
        print(f"{100*rms:.2f} {100*mean:+.2f} {k}")
    elif sys.argv[1] == "fisheye":
        print(f"{fisheye(sys.argv[2]):.6g}")
    else:
        sys.exit(__doc__)
