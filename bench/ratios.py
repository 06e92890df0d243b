"""The speed goals' ratios, from runs interleaved in time (`make bench-ratios`).

This host's speed swings by up to 40 % within minutes (README, Measurements), so one harness run
that times native, wasm and PyTorch one after the other carries that swing into their ratios.
Here each cycle runs the three workloads back to back at a small scale (a few seconds each), the
order rotated from cycle to cycle, and takes the ratios within the cycle; the median over the
cycles is the figure, and the range shows the swing that remains.

    python bench/ratios.py CYCLES SCALE NATIVE_BIN TORCH_PYTHON OUT.json [chromium] [relaxed]

With `chromium` each cycle also runs the workload in headless Chromium, in a module worker on
the page's wasm package (tests/browser/bench-wasm.mjs; `make dist` first). With `relaxed` each
cycle also runs the opt-in relaxed package (relaxed multiply-add, `make pkg-relaxed`) under
Node with V8's relaxed-SIMD flag, and in Chromium too with `chromium`.

Only the standard library: PyTorch runs in TORCH_PYTHON's own process (bench/torch_update.py).
"""

import json
import os
import statistics
import subprocess
import sys
import tempfile

BATCHES = ("1024", "256")


def run(name, scale, native_bin, torch_python, here):
    """One workload at `scale`: its JSON (update_rounds_per_s, act_us)."""
    out = tempfile.NamedTemporaryFile(suffix=".json", delete=False).name
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    root = os.path.join(here, "..")
    node = os.path.join(here, "wasm-node.mjs")
    tab = os.path.join(root, "tests", "browser", "bench-wasm.mjs")
    flag = "--experimental-wasm-relaxed-simd"
    cmd = {
        "native": [native_bin, "bench", "--json", "--scale", scale, "--out", out],
        "wasm": ["node", node, scale, out],
        "chromium": ["node", tab, scale, out],
        "wasm-relaxed": ["node", flag, node, scale, out],
        "chromium-relaxed": ["node", tab, scale, out],
        "torch": [torch_python, os.path.join(here, "torch_update.py"), scale, out],
    }[name]
    if name == "wasm-relaxed":
        env["BENCH_PKG"] = os.path.join(root, "target", "pkg-node-relaxed")
    if name == "chromium-relaxed":
        env["BENCH_PKG"] = os.path.join(root, "target", "pkg-web-relaxed")
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=env)
    with open(out) as f:
        res = json.load(f)
    os.unlink(out)
    return res


def main():
    extra = sys.argv[6:]
    if len(sys.argv) < 6 or len(set(extra)) != len(extra) or not set(extra) <= {"chromium", "relaxed"}:
        sys.exit("usage: ratios.py CYCLES SCALE NATIVE_BIN TORCH_PYTHON OUT.json [chromium] [relaxed]")
    cycles, scale, native_bin, torch_python, out = sys.argv[1:6]
    here = os.path.dirname(os.path.abspath(__file__))
    wasms = ["wasm"] + (["chromium"] if "chromium" in extra else [])
    if "relaxed" in extra:
        wasms += [n + "-relaxed" for n in wasms]
    names = ["native", "torch"] + wasms
    rows = []
    for c in range(int(cycles)):
        order = names[c % len(names):] + names[:c % len(names)]
        res = {n: run(n, scale, native_bin, torch_python, here) for n in order}
        t = res["torch"]["update_rounds_per_s"]
        row = {"cycle": c + 1, "order": order}
        for n in ["native"] + wasms:
            for b in BATCHES:
                row[f"{n}_{b}"] = res[n]["update_rounds_per_s"][b] / t[b]
            row[f"{n}_act_us"] = res[n]["act_us"]
            # The roofline (issue 32): the round's GFLOP/s at batch 1024 against the FMA peak
            # the native run measured on this core in this cycle.
            row[f"{n}_of_peak"] = res[n]["update_gflops"] / res["native"]["peak_gflops"]
            if n != "native":
                # And against the peak of its own build, measured in the same run: WebAssembly
                # SIMD's multiply-then-add as the product kernel's step does it, operands in
                # the first-level cache (src/experiments/roofline.rs); its products alone too.
                own = res[n]["peak_gflops"]
                row[f"{n}_peak_gflops"] = own
                row[f"{n}_of_own_peak"] = res[n]["update_gflops"] / own
                row[f"{n}_products_of_own_peak"] = res[n]["matmul_gflops"]["forward"] / own
        row["native_peak_gflops"] = res["native"]["peak_gflops"]
        # Which native kernel ran (`gemm-avx512` on an AVX-512 CPU, `gemm` elsewhere or for NATIVE_AVX2=1).
        row["native_kernel"] = res["native"]["roofline"]["product_kernel"]
        for b in BATCHES:
            row[f"torch_{b}"] = t[b]
            row[f"native_rounds_{b}"] = res["native"]["update_rounds_per_s"][b]
        rows.append(row)
        parts = [
            f"{n}/PyTorch {row[n + '_1024']:.2f}x, {row[n + '_256']:.2f}x, act {row[n + '_act_us']:.2f} us, "
            f"{100 * row[n + '_of_peak']:.0f} % of peak"
            for n in ["native"] + wasms
        ]
        print(f"cycle {c + 1} ({' '.join(order)}): " + " | ".join(parts), flush=True)
    keys = [k for k in rows[0] if k not in ("cycle", "order", "native_kernel")]
    summary = {
        k: {
            "median": statistics.median(r[k] for r in rows),
            "min": min(r[k] for r in rows),
            "max": max(r[k] for r in rows),
        }
        for k in keys
    }
    with open(out, "w") as f:
        json.dump({"scale": float(scale), "cycles": rows, "summary": summary}, f, indent=1)
        f.write("\n")
    s = summary
    fmt = lambda k: f"{s[k]['median']:.2f}x ({s[k]['min']:.2f}-{s[k]['max']:.2f})"
    print(f"median over {cycles} cycles (range):")
    pct = lambda k: f"{100 * s[k]['median']:.0f} % ({100 * s[k]['min']:.0f}-{100 * s[k]['max']:.0f})"
    peak = s["native_peak_gflops"]
    kernels = sorted({r["native_kernel"] for r in rows})
    print(f"  native build's product kernel: {', '.join(kernels)}")
    print(f"  native/PyTorch: batch 1024 {fmt('native_1024')}, 256 {fmt('native_256')}; goal 3x at both")
    print(f"  native update round at batch 1024: {pct('native_of_peak')} of the measured f32 FMA peak "
          f"({peak['median']:.0f} GFLOP/s, {peak['min']:.0f}-{peak['max']:.0f}); goal 50 %")
    for n in wasms:
        label = n.replace("wasm-relaxed", "wasm (relaxed, Node)")
        print(f"  {label}/PyTorch: batch 1024 {fmt(n + '_1024')}, 256 {fmt(n + '_256')}; goal 1.0x, 2.5x")
        own = s[n + "_peak_gflops"]
        print(f"  {n} update round: {pct(n + '_of_peak')} of the native FMA peak; "
              f"{pct(n + '_of_own_peak')} of its own SIMD peak ({own['median']:.1f} GFLOP/s, "
              f"{own['min']:.1f}-{own['max']:.1f}), its forward product alone {pct(n + '_products_of_own_peak')}")
        print(f"  {n} act {s[n + '_act_us']['median']:.2f} us; goal < 3 us")


if __name__ == "__main__":
    main()
