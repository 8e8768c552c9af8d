// The batch workers' two wasm builds timed in Node (the same engine family as
// Chromium, no browser, no page): quad-steps per CPU second of this thread, so
// that the figure holds on a machine shared with other work, where wall time
// does not. Not a CI step: a measurement (README, "Speed").
//
//   node tests/e2e/bench-workers-wasm.mjs [SPEC.json] [--rounds 3] [--draws 200]
//
// SPEC.json defaults to target/e2e/workers-spec.json (written by
// workers.e2e.mjs: the lab's A and B presets in the 400-run Monte Carlo it times).
// Each round runs the whole batch in every mode, in turn: the simd128 build on
// its own lanes (`lanes()`), the simd128 build one run at a time, the baseline
// build one run at a time (what a browser without simd128 runs), the baseline
// build on 4 lanes; groups of `lanes` runs as web/batch-worker.js takes them.
// Checks that every mode's rows equal the baseline's one at a time, then
// prints each mode's median and its ratio to the baseline's.

import { readFileSync } from "node:fs";
import path from "node:path";
import { root, dist } from "./harness.mjs";
import { takeCount, median, loadBatchSpec } from "./bench-common.mjs";

const args = process.argv.slice(2);
const rounds = takeCount(args, "--rounds", 3);
const draws = takeCount(args, "--draws", 200);
const specFile = args[0] ?? path.join(root, "target", "e2e", "workers-spec.json");
const { spec, specText, stepsPerRun } = loadBatchSpec(specFile, draws);

async function load(name) {
    const m = await import(path.join(dist, "worker", `${name}.js`));
    m.initSync({ module: readFileSync(path.join(dist, "worker", `${name}_bg.wasm`)) });
    return m;
}
const simd = await load("sosmc_worker_simd");
const base = await load("sosmc_worker");
if (!simd.simd128() || base.simd128()) throw new Error("the builds are not what their names say");

const modes = [
    { name: `simd128, ${simd.lanes()} lanes`, core: simd, lanes: simd.lanes() },
    { name: "simd128, 1 lane", core: simd, lanes: 1 },
    { name: "baseline, 1 lane", core: base, lanes: 1 },
    { name: "baseline, 4 lanes", core: base, lanes: 4 },
];

function runAll(mode) {
    const runner = new mode.core.BatchRunner(specText);
    const n = runner.len();
    const rows = [];
    const c0 = process.cpuUsage();
    for (let k = 0; k < n; k += mode.lanes) {
        const group = Array.from({ length: Math.min(mode.lanes, n - k) }, (_, i) => k + i);
        if (group.length === 1) rows.push(runner.run(group[0]));
        else rows.push(...runner.run_many(Uint32Array.from(group), mode.lanes));
    }
    const c = process.cpuUsage(c0);
    runner.free();
    const cpuS = (c.user + c.system) / 1e6;
    const ok = rows.filter((r) => JSON.parse(r).row.status === "ok").length;
    return { rows, qps: (ok * stepsPerRun) / cpuS, cpuS };
}

const figs = modes.map(() => []);
// The reference rows: the baseline build, one run at a time (also a warm-up).
const reference = runAll(modes[2]).rows;
for (let r = 1; r <= rounds; r++) {
    const line = [];
    for (const [i, mode] of modes.entries()) {
        const out = runAll(mode);
        figs[i].push(out.qps);
        line.push(`${mode.name} ${out.qps.toPrecision(3)} (${out.cpuS.toFixed(2)} s CPU)`);
        const bad = out.rows.findIndex((x, j) => x !== reference[j]);
        if (bad >= 0 || out.rows.length !== reference.length) throw new Error(`${mode.name}: row ${bad} differs from the baseline's`);
    }
    console.log(`round ${r}: ${line.join("; ")}`);
}
const baseMed = median(figs[2]);
console.log(`Node ${process.version}, ${spec.monte_carlo.draws * spec.monte_carlo.variants.length} runs of ${stepsPerRun} steps, quad-steps per CPU second, medians of ${rounds} rounds:`);
for (const [i, mode] of modes.entries()) {
    const ratios = figs[i].map((x, r) => (x / figs[2][r]).toFixed(2));
    console.log(`  ${mode.name.padEnd(20)} ${median(figs[i]).toPrecision(3)}  ${(median(figs[i]) / baseMed).toFixed(2)}× baseline (rounds ${ratios.join(", ")})`);
}
console.log("every mode's rows equal the baseline's, one at a time");
