// Side-by-side speed of the batch web workers of several builds of the page, in
// one headless Chromium, the pages taking turns within each round: a
// measurement, not a CI step (README, "Speed").
//
//   node tests/e2e/bench-pages.mjs NAME=DIR[?QUERY] ... [--rounds 3] [--workers 1,2] [--draws 200]
//
// e.g. `old=../wt-old/dist today=dist today-nosimd=dist?nosimd`. Each DIR is a
// built dist/ (scripts/web --build-only of any commit whose app module exports
// the pool handle `SosmcWorkers`), served by this checkout's web/serve.py on a
// port of its own. Each page flies the batch of tests/e2e/workers.e2e.mjs with
// its own default scenarios: a Monte Carlo of DRAWS draws × 2 variants (the A
// and B presets, reference and s33), spread 10 %, seed 2025, no wind (400 runs
// of the paper's 50 s scenario). Figures per batch: quad-steps per wall second
// and per CPU second of the workers' threads (the renderer processes' CPU time
// over the batch less that of the threads alive at both ends, from /proc), which
// the machine's other load stretches far less than wall time. Prints each page's
// medians, and each page's per-round ratios to the first page; writes
// target/e2e/bench-pages.json.

import { mkdirSync, writeFileSync, existsSync } from "node:fs";
import { loadavg } from "node:os";
import path from "node:path";
import { chromium } from "playwright-core";
import { rendererCpu, workersCpuS } from "./worker-cpu.mjs";
import { takeOption, median } from "./bench-common.mjs";
import { root, outDir, chromiumPath, viewport, launchArgs, startServer, stopServer } from "./harness.mjs";

const args = process.argv.slice(2);
const rounds = Number(takeOption(args, "--rounds", 3));
const workerCounts = takeOption(args, "--workers", "1,2").split(",").map(Number);
const draws = Number(takeOption(args, "--draws", 200));
if (!(rounds >= 1) || workerCounts.some((c) => !(c >= 1)) || !(draws >= 1)) {
    throw new Error("--rounds, --workers and --draws need positive numbers");
}
const pages = args.map((a) => {
    const m = a.match(/^([^=]+)=([^?]+)(\?.*)?$/);
    if (!m) throw new Error(`not NAME=DIR[?QUERY]: ${a}`);
    const dir = path.resolve(m[2]);
    if (!existsSync(path.join(dir, "index.html"))) throw new Error(`${dir}: no index.html (build it with scripts/web --build-only)`);
    return { name: m[1], dir, query: m[3] ?? "" };
});
if (pages.length === 0) throw new Error("give at least one NAME=DIR[?QUERY]");


const servers = [];
let browser = null;
try {
    browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: launchArgs });
    const byDir = new Map();
    for (const p of pages) {
        if (!byDir.has(p.dir)) {
            const s = await startServer(p.dir);
            servers.push(s);
            byDir.set(p.dir, s);
        }
        p.url = byDir.get(p.dir).url + p.query;
        const context = await browser.newContext({ viewport, deviceScaleFactor: 1 });
        const page = await context.newPage();
        p.errors = [];
        page.on("pageerror", (err) => p.errors.push(err.message));
        await page.goto(p.url, { waitUntil: "load" });
        await page.waitForFunction(() => {
            try { return JSON.parse(window.sosmcLab.state()).frames > 0; } catch { return false; }
        }, null, { timeout: 60000 });
        p.page = page;
        p.spec = await page.evaluate((draws) => {
            const s = JSON.parse(window.sosmcLab.state());
            const variants = [{ name: "reference", scenario: s.params.a }, { name: "s33", scenario: s.params.b }];
            return JSON.stringify({ monte_carlo: { draws, spread_pct: 10, seed: 2025, wind: 0, vary_noise: false, variants } });
        }, draws);
        const sc = JSON.parse(p.spec).monte_carlo.variants[0].scenario;
        p.stepsPerRun = Math.round(sc.duration / sc.dt);
        await page.evaluate(async () => {
            const app = await import("./pkg/sosmc_app.js");
            window.__bench = (spec, n, count) => new Promise((resolve) => {
                const t0 = performance.now();
                let pool;
                try {
                    pool = app.SosmcWorkers.start(spec, Uint32Array.from([...Array(n).keys()]), count);
                } catch (err) {
                    resolve({ error: String(err?.message ?? err) });
                    return;
                }
                const frame = () => {
                    const st = JSON.parse(pool.poll());
                    if (st.finished) {
                        const ms = performance.now() - t0;
                        const rows = JSON.parse(pool.rows());
                        pool.free();
                        resolve({ ms, error: st.error ?? null, ok: rows.filter((x) => x.row.status === "ok").length, n: rows.length });
                        return;
                    }
                    requestAnimationFrame(frame);
                };
                requestAnimationFrame(frame);
            });
        });
        console.log(`${p.name}: ${p.url}, ${p.stepsPerRun} steps per run`);
    }
    console.log(`Chromium ${browser.version()}; ${rounds} rounds; ${2 * draws} runs; workers ${workerCounts.join(", ")}`);
    const figs = {};
    const loads = [];
    for (let round = 1; round <= rounds; round++) {
        loads.push(loadavg()[0]);
        for (const count of workerCounts) {
            for (const p of pages) {
                const cpu0 = rendererCpu();
                const r = await p.page.evaluate(({ spec, n, count }) => window.__bench(spec, n, count), { spec: p.spec, n: 2 * draws, count });
                const cpuS = workersCpuS(cpu0, rendererCpu());
                if (r.error) throw new Error(`${p.name}: ${r.error}`);
                if (r.n !== 2 * draws) throw new Error(`${p.name}: ${r.n} rows of ${2 * draws}`);
                const steps = r.ok * p.stepsPerRun;
                const f = { wall_s: r.ms / 1000, cpu_s: cpuS, per_s: steps / (r.ms / 1000), per_cpu_s: steps / cpuS, ok: r.ok };
                (figs[`${p.name}/${count}`] ??= []).push(f);
                console.log(`round ${round}, ${count} worker(s), ${p.name}: ${f.wall_s.toFixed(2)} s wall, ${cpuS.toFixed(2)} CPU s, ` +
                    `${f.per_s.toPrecision(3)} quad-steps/s, ${f.per_cpu_s.toPrecision(3)} per CPU s (${r.ok} runs ok)`);
            }
        }
    }
    loads.push(loadavg()[0]);
    const summary = {};
    const first = pages[0].name;
    for (const count of workerCounts) {
        for (const p of pages) {
            const fs = figs[`${p.name}/${count}`];
            const base = figs[`${first}/${count}`];
            const s = {
                per_cpu_s: median(fs.map((f) => f.per_cpu_s)),
                per_s: median(fs.map((f) => f.per_s)),
                cpu_ratio_rounds: fs.map((f, i) => Number((f.per_cpu_s / base[i].per_cpu_s).toFixed(2))),
                wall_ratio_rounds: fs.map((f, i) => Number((f.per_s / base[i].per_s).toFixed(2))),
            };
            s.cpu_ratio_median = median(s.cpu_ratio_rounds);
            s.wall_ratio_median = median(s.wall_ratio_rounds);
            summary[`${p.name}/${count}`] = s;
            console.log(`${count} worker(s) ${p.name}: per CPU s ${s.per_cpu_s.toPrecision(3)} (×${first}: median ${s.cpu_ratio_median}, rounds ${s.cpu_ratio_rounds.join(", ")}); ` +
                `wall ${s.per_s.toPrecision(3)} (median ${s.wall_ratio_median}, rounds ${s.wall_ratio_rounds.join(", ")})`);
        }
    }
    console.log(`load average (1 min) at each round's start and the end: ${loads.map((l) => l.toFixed(1)).join(", ")}`);
    for (const p of pages) if (p.errors.length) console.log(`page errors on ${p.name}: ${p.errors.join(" | ")}`);
    mkdirSync(outDir, { recursive: true });
    writeFileSync(path.join(outDir, "bench-pages.json"), JSON.stringify({
        chromium: browser.version(), rounds, draws, pages: pages.map(({ name, dir, query }) => ({ name, dir: path.relative(root, dir), query })),
        load: loads, figures: figs, summary,
    }, null, 2));
} finally {
    if (browser) await browser.close().catch(() => {});
    for (const s of servers) stopServer(s);
}
