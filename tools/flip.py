#!/usr/bin/env python3
"""Mean LDR-FLIP of two PNG files (tools/benchlib/flip.py, written from the paper):

    python3 tools/flip.py REFERENCE.png TEST.png

Importing this file gives the same functions as benchlib.flip (flip_map, flip_mean, srgb_to_linear,
linear_to_srgb, DEFAULT_PPD), so code that did `import flip` keeps working.
"""
import sys

from benchlib.flip import DEFAULT_PPD, flip_map, flip_mean, linear_to_srgb, srgb_to_linear  # noqa: F401


def main(argv):
    if len(argv) != 3:
        print(__doc__)
        return 2
    import matplotlib.image as mpimg
    a, b = (mpimg.imread(p)[..., :3] for p in argv[1:3])
    print(f"{flip_mean(a, b):.6f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
