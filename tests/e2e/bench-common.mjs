// What the speed scripts outside CI share (bench-pages.mjs, bench-workers-wasm.mjs,
// bench-worker-builds.mjs): their options, their medians and the workers' batch.

import { readFileSync } from "node:fs";

/** The value after `name` in `args` (taken out of it, with `name`), or `dflt`. */
export function takeOption(args, name, dflt) {
    const i = args.indexOf(name);
    if (i < 0) return dflt;
    const v = args[i + 1];
    args.splice(i, 2);
    return v;
}

/** `takeOption` as a number ≥ 1; anything else throws, naming the option. */
export function takeCount(args, name, dflt) {
    const v = Number(takeOption(args, name, dflt));
    if (!Number.isFinite(v) || v < 1) throw new Error(`${name} needs a positive number`);
    return v;
}

/** The median of `xs` (NaN when empty). */
export function median(xs) {
    const s = [...xs].sort((a, b) => a - b);
    const n = s.length;
    return n === 0 ? NaN : n % 2 ? s[(n - 1) / 2] : (s[n / 2 - 1] + s[n / 2]) / 2;
}

/** The Monte Carlo batch spec in `file` (tests/e2e/workers.e2e.mjs writes
 * target/e2e/workers-spec.json) with `draws` draws: the spec, its JSON text and
 * the steps of one run. */
export function loadBatchSpec(file, draws) {
    const spec = JSON.parse(readFileSync(file, "utf8"));
    if (!spec.monte_carlo) throw new Error(`${file}: not a Monte Carlo spec`);
    spec.monte_carlo.draws = draws;
    const sc = spec.monte_carlo.variants[0].scenario;
    return { spec, specText: JSON.stringify(spec), stepsPerRun: Math.round(sc.duration / sc.dt) };
}
