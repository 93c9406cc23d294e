"""The benches' shared code. The scripts in tools/ are command lines over it; nothing here imports them.

    files    the renderer's EXR images (a numpy + zlib reader) and result CSVs
    scenes   scene builders: the head of bench.py, the bench_methods.py scenes, the curtain, the sweeps
    runner   running filiform-render: raw --stats runs, the Renderer (EXR and peak memory), cached references
    metrics  compositing over the background, RMSE / PSNR / alpha RMSE, FLIP
    flip     LDR-FLIP in numpy (used when the flip_evaluator package is not importable)
    plots    bench_methods.py's charts (matplotlib, Agg)
    layout   the import rule below, checked by bench_methods.py --smoke

Submodules import only each other (scenes and files: nothing of the package), so the import graph has no
cycle. Nothing is imported here: the scripts name the submodules they use, and `plots` (matplotlib) loads
only where a chart is drawn.
"""
