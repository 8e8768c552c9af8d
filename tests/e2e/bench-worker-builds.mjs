// The batch worker's wasm builds of several checkouts side by side in one
// headless Chromium page, taking turns within each round: the worker modules
// alone (no app, no web workers), each mode flying the workers' Monte Carlo
// batch on the page's own thread. A measurement, not a CI step (README, "Speed").
//
//   node tests/e2e/bench-worker-builds.mjs NAME=DIST ... [--rounds 5] [--draws 200] [--spec FILE]
//
// Each DIST holds worker/sosmc_worker{,_simd}{.js,_bg.wasm} as scripts/web
// writes them. Modes per DIST: the simd128 build on its lanes, and the
// baseline build one run at a time (what 42abd86's page flew, and a browser
// without simd128 still does). Figures: quad-steps per CPU second of the
// renderer (from /proc; the batch is all it runs meanwhile) and per wall
// second. The batch is tests/e2e/workers.e2e.mjs's (target/e2e/workers-spec.json,
// which that test writes): DRAWS draws of its two variants. Every mode's rows
// must equal the first DIST's baseline rows, else the script stops. Prints each
// round, then each mode's median and its per-round ratios to the first DIST's
// baseline.

import { existsSync, writeFileSync, mkdtempSync, cpSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { chromium } from "playwright-core";
import { rendererCpu } from "./worker-cpu.mjs";
import { root, chromiumPath, launchArgs, startServer, stopServer } from "./harness.mjs";
import { takeOption, takeCount, median, loadBatchSpec } from "./bench-common.mjs";

const args = process.argv.slice(2);
const rounds = takeCount(args, "--rounds", 5);
const draws = takeCount(args, "--draws", 200);
const specFile = takeOption(args, "--spec", path.join(root, "target", "e2e", "workers-spec.json"));
const { spec, specText, stepsPerRun } = loadBatchSpec(specFile, draws);

// One folder served: each DIST's worker files under its own name, and a blank page.
const serveDir = mkdtempSync(path.join(tmpdir(), "sosmc-worker-builds-"));
writeFileSync(path.join(serveDir, "index.html"), "<!doctype html><title>worker builds</title>\n");
const dists = args.map((a) => {
    const m = a.match(/^([A-Za-z0-9_-]+)=(.+)$/);
    if (!m) throw new Error(`not NAME=DIST: ${a}`);
    const src = path.join(path.resolve(m[2]), "worker");
    for (const f of ["sosmc_worker.js", "sosmc_worker_bg.wasm", "sosmc_worker_simd.js", "sosmc_worker_simd_bg.wasm"]) {
        if (!existsSync(path.join(src, f))) throw new Error(`${src}: no ${f} (build it with scripts/web --build-only)`);
    }
    cpSync(src, path.join(serveDir, m[1]), { recursive: true });
    return m[1];
});
if (dists.length === 0) throw new Error("give at least one NAME=DIST");


let browser = null;
let server = null;
try {
    server = await startServer(serveDir);
    browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: launchArgs });
    const page = await browser.newPage();
    await page.goto(server.url + "index.html");
    // Loads every build once (wasm-bindgen's `--target web` init fetches the
    // .wasm beside its module), then checks each says what it is.
    const lanes = await page.evaluate(async (names) => {
        globalThis.builds = {};
        const out = {};
        for (const n of names) {
            for (const kind of ["sosmc_worker", "sosmc_worker_simd"]) {
                const m = await import(`/${n}/${kind}.js`);
                await m.default();
                globalThis.builds[`${n}/${kind}`] = m;
            }
            const simd = globalThis.builds[`${n}/sosmc_worker_simd`];
            const base = globalThis.builds[`${n}/sosmc_worker`];
            if (!simd.simd128() || base.simd128()) throw new Error(`${n}: the builds are not what their names say`);
            out[n] = simd.lanes();
        }
        return out;
    }, dists);
    const modes = dists.flatMap((n) => [
        { name: `${n} simd128 ${lanes[n]} lanes`, build: `${n}/sosmc_worker_simd`, lanes: lanes[n] },
        { name: `${n} baseline 1 lane`, build: `${n}/sosmc_worker`, lanes: 1 },
    ]);
    const fly = async (mode) => {
        const c0 = rendererCpu();
        const out = await page.evaluate(({ build, lanes, specText }) => {
            const m = globalThis.builds[build];
            const t0 = performance.now();
            const runner = new m.BatchRunner(specText);
            const n = runner.len();
            const rows = [];
            for (let k = 0; k < n; k += lanes) {
                const group = Array.from({ length: Math.min(lanes, n - k) }, (_, i) => k + i);
                if (group.length === 1) rows.push(runner.run(group[0]));
                else rows.push(...runner.run_many(Uint32Array.from(group), lanes));
            }
            runner.free();
            return { rows, ms: performance.now() - t0 };
        }, { build: mode.build, lanes: mode.lanes, specText });
        const c1 = rendererCpu();
        const ok = out.rows.filter((r) => JSON.parse(r).row.status === "ok").length;
        const cpuS = c0 && c1 ? c1.total - c0.total : NaN;
        return { rows: out.rows, cpuQps: (ok * stepsPerRun) / cpuS, wallQps: (ok * stepsPerRun) / (out.ms / 1e3) };
    };
    // The reference rows (and a warm-up): the first DIST's baseline.
    const reference = (await fly(modes[1])).rows;
    const figs = modes.map(() => ({ cpu: [], wall: [] }));
    for (let r = 1; r <= rounds; r++) {
        const line = [];
        for (let o = 0; o < modes.length; o++) {
            const i = (o + r) % modes.length;
            const out = await fly(modes[i]);
            const bad = out.rows.findIndex((x, j) => x !== reference[j]);
            if (bad >= 0 || out.rows.length !== reference.length) throw new Error(`${modes[i].name}: row ${bad} differs from the reference`);
            figs[i].cpu.push(out.cpuQps);
            figs[i].wall.push(out.wallQps);
            line.push(`${modes[i].name} ${out.cpuQps.toPrecision(3)}`);
        }
        console.log(`round ${r}: ${line.join("; ")}`);
    }
    const version = browser.version();
    console.log(`Chromium ${version}, ${draws * spec.monte_carlo.variants.length} runs of ${stepsPerRun} steps; quad-steps per CPU second (per wall second), medians of ${rounds} rounds, and per-round ratios to ${modes[1].name}:`);
    for (const [i, mode] of modes.entries()) {
        const ratios = figs[i].cpu.map((x, r) => x / figs[1].cpu[r]);
        console.log(`  ${mode.name.padEnd(28)} ${median(figs[i].cpu).toPrecision(3)} (${median(figs[i].wall).toPrecision(3)})  ${median(ratios).toFixed(3)}× (rounds ${ratios.map((x) => x.toFixed(2)).join(", ")})`);
    }
    console.log("every mode's rows equal the reference's");
} finally {
    if (browser) await browser.close().catch(() => {});
    stopServer(server);
    rmSync(serveDir, { recursive: true, force: true });
}
