// Browser test of the batch web workers and of the warm-up of the live re-run.
//
//   node tests/e2e/workers.e2e.mjs        (after `scripts/web --build-only`)
//
// Serves dist/ on a free 127.0.0.1 port (web/serve.py, stopped by its own PID) and
// drives Debian's Chromium headless through playwright-core. The pool under test
// is the app's own `Workers` (crates/sosmc-app/src/workers.rs), reached from the
// page through its script handle `SosmcWorkers` (exported by the app's module,
// which the page has already loaded); the workers are dist/batch-worker.js, each
// with its own instance of the core's small wasm (dist/worker/).
//
// Checks, each one line; the first failure stops the run:
//  1. the worker's files are served with JavaScript / wasm types;
//  2. each build of the worker is the one asked for: the page as it is loads the
//     simd128 build (worker/sosmc_worker_simd_bg.wasm, two runs at a time in
//     lockstep) where the browser validates simd128, and `?nosimd` (the page
//     without it, as a browser without simd128 sees it) only the baseline build;
//     SOSMC_E2E_MODES adds pages (a comma list of page queries, `default` for
//     none; e.g. `default,nosimd,nosimd&lanes=4,lanes=1`: other lane counts);
//  3. on each of those pages, rows from the workers equal the rows of the baseline
//     wasm run one at a time on the page's main thread (run_rows) and, unless
//     SOSMC_E2E_NATIVE_ROWS=0, the native scalar rows (`cargo run -p sosmc-worker
//     --example native_rows`, or the binary in $SOSMC_NATIVE_ROWS), for a small Monte Carlo study and a patch list with
//     a refused patch (bit for bit: lockstep and simd128 change no row);
//  4. the speed goal: 200 draws × 2 variants (A = reference, B = s33, the paper's
//     comparison: 400 runs) with 2 workers in ≤ SOSMC_E2E_WORKERS_GOAL_S (6) s,
//     and the same with 1 worker (reported), on each page (simd128 and
//     baseline side by side, SOSMC_E2E_ROUNDS (1) rounds in alternation; the
//     medians and the ratios to the baseline are printed); the page's animation-frame
//     intervals while they run stay under SOSMC_E2E_FRAME_LIMIT_MS (50) ms, bar
//     at most 1 % of them (the page polls the pool once per frame, as the lab
//     does); every run gives the same rows;
//     With SOSMC_E2E_PLAYBACK=1 also (reported only): the frame intervals while the
//     lab plays back, without workers and with 2 (headless Chromium draws with
//     swiftshader on the CPU, so this measures the 2 cores shared three ways);
//  5. cancel stops the workers; a spec the workers refuse is reported as error();
//     a worker whose script or wasm (either build) cannot load is an error();
//  6. warm-up: the first re-run of A a script triggers after load, with the
//     warm-up (it waits until `window.sosmcWarmup` says done) and without it
//     (`?nowarmup`), and the steady re-run after it, beside the native median of
//     the paper run (`target/{fast,release,debug}/sosmc bench`, the first there is,
//     or SOSMC_NATIVE_MS). Asserted:
//     the median over SOSMC_E2E_WARM_LOADS (5) loads of the first re-run after the
//     warm-up ≤ 1.5 × native (SOSMC_E2E_WARM_RATIO) only with SOSMC_E2E_WARM_ASSERT=1
//     (printed otherwise: too noisy on a shared 2-core machine).
// Writes target/e2e/workers-report.json. Closing line: `workers-e2e: N passed, N failed`.

import { spawnSync } from "node:child_process";
import { mkdirSync, mkdtempSync, rmSync, writeFileSync, existsSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { chromium } from "playwright-core";
import { rendererCpu, workersCpuS } from "./worker-cpu.mjs";
import { root, dist, outDir, chromiumPath, viewport, launchArgs, fail, CheckFailed, checker, overallGuard, missingFromDist, stopServer, startServer, nativeCommand } from "./harness.mjs";

const goalS = Number(process.env.SOSMC_E2E_WORKERS_GOAL_S ?? 6);
const frameLimitMs = Number(process.env.SOSMC_E2E_FRAME_LIMIT_MS ?? 50);
const warmRatio = Number(process.env.SOSMC_E2E_WARM_RATIO ?? 1.5);
// Printed, not asserted, unless asked: on a 2-core machine shared with builds a
// single re-run varies from 8 to 60 ms (the first re-run is one run per page load).
const warmAssert = process.env.SOSMC_E2E_WARM_ASSERT === "1";
const nativeRows = process.env.SOSMC_E2E_NATIVE_ROWS !== "0";
const playback = process.env.SOSMC_E2E_PLAYBACK === "1";
const draws = Number(process.env.SOSMC_E2E_DRAWS ?? 200);
const rounds = Math.max(1, Number(process.env.SOSMC_E2E_ROUNDS ?? 1));
/** The pages compared: their queries ("" = the page as it is). */
const modes = [...new Set((process.env.SOSMC_E2E_MODES ?? "default,nosimd").split(",")
    .map((m) => m.trim()).filter((m) => m !== "").map((m) => (m === "default" ? "" : m)))];
const modeName = (q) => (q === "" ? "default" : q);
/** The worker wasm files of the two builds. */
const simdWasm = "worker/sosmc_worker_simd_bg.wasm";
const baseWasm = "worker/sosmc_worker_bg.wasm";
const steadyRuns = 5;
/** Pause between two re-runs: the frame that shows one (drawn by swiftshader on the CPU) is over before the next. */
const rerunGapMs = 400;
/** Fresh page loads per mode (with and without the warm-up); the medians are reported. */
const warmLoads = Number(process.env.SOSMC_E2E_WARM_LOADS ?? 5);
const hookTimeoutMs = 30000;
const overallTimeoutMs = Number(process.env.SOSMC_E2E_TIMEOUT_MS ?? 300000);

const report = { checks: [], figures: {} };
const { tally, check } = checker(report);
let server = null;
let browser = null;
const tempDirs = [];

async function cleanup() {
    if (browser) {
        await browser.close().catch(() => {});
        browser = null;
    }
    if (server) {
        stopServer(server);
        server = null;
    }
    for (const d of tempDirs.splice(0)) rmSync(d, { recursive: true, force: true });
}

const median = (xs) => {
    const s = [...xs].sort((a, b) => a - b);
    const n = s.length;
    return n === 0 ? NaN : n % 2 ? s[(n - 1) / 2] : (s[n / 2 - 1] + s[n / 2]) / 2;
};
const pct = (xs, p) => {
    const s = [...xs].sort((a, b) => a - b);
    return s.length ? s[Math.min(s.length - 1, Math.floor((p / 100) * s.length))] : NaN;
};
const f1 = (v) => (typeof v === "number" ? v.toFixed(1) : String(v));

/** A fresh page (its own context: its own caches and compiled code) on the lab at `url`. */
async function openLab(url) {
    const context = await browser.newContext({ viewport, deviceScaleFactor: 1 });
    const page = await context.newPage();
    const errors = [];
    page.on("console", (msg) => { if (msg.type() === "error") errors.push(msg.text()); });
    page.on("pageerror", (err) => errors.push(`uncaught: ${err.message}`));
    page.on("response", (res) => { if (res.status() >= 400) errors.push(`HTTP ${res.status()} for ${res.url()}`); });
    // Every .wasm fetched, the workers' too (a dedicated worker's requests are its context's).
    const wasmFetched = [];
    context.on("request", (req) => {
        const u = new URL(req.url());
        if (u.pathname.endsWith(".wasm")) wasmFetched.push(u.pathname.slice(1));
    });
    await page.goto(url, { waitUntil: "load" });
    await page.waitForFunction(() => {
        const panic = document.getElementById("panic_message")?.textContent.trim();
        if (panic) return true;
        try { return JSON.parse(window.sosmcLab.state()).frames > 0; } catch { return false; }
    }, null, { timeout: hookTimeoutMs });
    const panic = await page.evaluate(() => document.getElementById("panic_message")?.textContent.trim());
    if (panic) fail(`the page shows an error: ${panic}`);
    return { context, page, errors, wasmFetched };
}

async function labState(page) {
    return JSON.parse(await page.evaluate(() => window.sosmcLab.state()));
}

/** Installs the page-side helpers: the app's module and the worker's module, and a pool runner. */
async function installHelpers(page) {
    await page.evaluate(async () => {
        const app = await import("./pkg/sosmc_app.js");
        const core = await import("./worker/sosmc_worker.js");
        await core.default();
        window.__t = {
            app,
            core,
            /** Runs `indices` on `count` workers, polling once per animation frame. */
            runPool(spec, indices, count, { cancelAfter = null } = {}) {
                return new Promise((resolve) => {
                    const intervals = [];
                    let last = performance.now();
                    const t0 = last;
                    let pool;
                    try {
                        pool = app.SosmcWorkers.start(spec, Uint32Array.from(indices), count);
                    } catch (err) {
                        resolve({ startError: String(err?.message ?? err) });
                        return;
                    }
                    let status = null;
                    let cancelledAt = null;
                    const frame = (now) => {
                        intervals.push(now - last);
                        last = now;
                        status = JSON.parse(pool.poll());
                        if (cancelAfter !== null && cancelledAt === null && status.done >= cancelAfter) {
                            pool.cancel();
                            cancelledAt = status.done;
                        }
                        if (status.finished) {
                            const ms = performance.now() - t0;
                            const finish = () => {
                                const after = JSON.parse(pool.poll());
                                const rows = pool.rows();
                                pool.free();
                                resolve({ ms, status, after, rows, intervals, cancelledAt });
                            };
                            // After a cancel: wait a little to see that nothing more arrives.
                            if (cancelledAt !== null) setTimeout(finish, 300);
                            else finish();
                            return;
                        }
                        requestAnimationFrame(frame);
                    };
                    requestAnimationFrame(frame);
                });
            },
        };
    });
}

function sameRows(label, got, want) {
    const a = JSON.parse(got);
    const b = JSON.parse(want);
    if (a.length !== b.length) fail(`${label}: ${a.length} rows, expected ${b.length}`);
    for (let i = 0; i < a.length; i++) {
        const x = JSON.stringify(a[i]);
        const y = JSON.stringify(b[i]);
        if (x !== y) fail(`${label}: row ${i} differs:\n  got  ${x.slice(0, 400)}\n  want ${y.slice(0, 400)}`);
    }
    return a.length;
}

/** The native median of the paper run, from the fastest CLI build there is (or SOSMC_NATIVE_MS). */
function nativeMs() {
    if (process.env.SOSMC_NATIVE_MS) return { ms: Number(process.env.SOSMC_NATIVE_MS), from: "SOSMC_NATIVE_MS" };
    // fast: fat LTO (what the README quotes); release: thin LTO; debug: the core at
    // opt-level 3 (profile.dev.package.sosmc) but no LTO, a little slower.
    for (const profile of ["fast", "release", "debug"]) {
        const bin = path.join(root, "target", profile, "sosmc");
        if (!existsSync(bin)) continue;
        const r = spawnSync(bin, ["bench", "--runs", "30", "--json"], { encoding: "utf8", timeout: 120000 });
        if (r.status !== 0) continue;
        try {
            const j = JSON.parse(r.stdout);
            return { ms: j.median_ms, min: j.min_ms, from: `target/${profile}/sosmc bench --runs 30` };
        } catch {
            continue;
        }
    }
    return null;
}

/** The first re-run of A after load, then `steadyRuns` more: sim_ms_a and set()'s wall time. */
async function rerunTimes(page, startPhi) {
    const out = [];
    for (let i = 0; i <= steadyRuns; i++) {
        const phi = Number((startPhi + 1e-4 * (i + 1)).toFixed(6));
        const r = await page.evaluate((p) => {
            const before = JSON.parse(window.sosmcLab.state()).version;
            const t0 = performance.now();
            const res = JSON.parse(window.sosmcLab.set(p));
            const wall = performance.now() - t0;
            const s = JSON.parse(window.sosmcLab.state());
            return { res, wall, sim: s.sim_ms_a, rerun: s.version !== before };
        }, JSON.stringify({ a: { controller: { gains: { boundary_layer: phi } } } }));
        if (r.res.ok !== true) fail(`set() refused Φ = ${phi}: ${JSON.stringify(r.res)}`);
        if (!r.rerun) fail(`set(Φ = ${phi}) did not re-run A`);
        out.push(r);
        await page.waitForTimeout(rerunGapMs);
    }
    return { first: out[0], steady: out.slice(1) };
}

async function main() {
    overallGuard(overallTimeoutMs, cleanup);

    const missing = missingFromDist(["index.html", "batch-worker.js", "worker/sosmc_worker.js", baseWasm, "worker/sosmc_worker_simd.js", simdWasm]);
    if (missing) {
        console.log(`FAIL no ${missing} in ${dist}: run scripts/web --build-only first`);
        tally.failed += 1;
        return;
    }
    server = await startServer();
    // SOSMC_E2E_JS_FLAGS: V8 flags for a measurement (e.g. `--no-liftoff`: every wasm
    // function compiled by the optimising tier from the start).
    const jsFlags = process.env.SOSMC_E2E_JS_FLAGS ? [`--js-flags=${process.env.SOSMC_E2E_JS_FLAGS}`] : [];
    browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: [...launchArgs, ...jsFlags] });
    console.log(`serving ${dist} at ${server.url}; Chromium ${browser.version()}`);

    await check("the worker's files are served with their types", async () => {
        const want = {
            "batch-worker.js": /^(text|application)\/javascript/,
            "worker/sosmc_worker.js": /^(text|application)\/javascript/,
            [baseWasm]: /^application\/wasm/,
            "worker/sosmc_worker_simd.js": /^(text|application)\/javascript/,
            [simdWasm]: /^application\/wasm/,
        };
        const seen = [];
        for (const [file, type] of Object.entries(want)) {
            for (const enc of ["br, gzip", "identity"]) {
                const res = await fetch(server.url + file, { headers: { "Accept-Encoding": enc } });
                const ct = res.headers.get("content-type") ?? "";
                if (res.status !== 200) fail(`${file} (${enc}): HTTP ${res.status}`);
                if (!type.test(ct)) fail(`${file} (${enc}): Content-Type ${ct}`);
                await res.arrayBuffer();
                if (enc === "identity") seen.push(`${file}: ${ct}`);
            }
        }
        const sizes = [];
        for (const [key, file] of [["worker_wasm_bytes", baseWasm], ["worker_simd_wasm_bytes", simdWasm]]) {
            const raw = await (await fetch(server.url + file, { headers: { "Accept-Encoding": "identity" } })).arrayBuffer();
            const br = await fetch(server.url + file, { headers: { "Accept-Encoding": "br" } });
            // fetch() decodes the body: the size on the wire is the header's.
            const brBytes = Number(br.headers.get("content-length"));
            await br.arrayBuffer();
            report.figures[key] = { raw: raw.byteLength, br_over_the_wire: brBytes, encoding: br.headers.get("content-encoding") };
            sizes.push(`${file} ${raw.byteLength} bytes raw (${br.headers.get("content-encoding")} ${brBytes})`);
        }
        return `${seen.join("; ")}; ${sizes.join("; ")}`;
    });

    // One page per mode (its own context), all open at once, so that the modes can
    // take turns in the speed rounds.
    const labs = [];
    for (const q of modes) {
        const l = await openLab(server.url + (q === "" ? "" : `?${q}`));
        await installHelpers(l.page);
        labs.push({ q, ...l });
    }
    const lab = labs[0];
    const page = lab.page;
    const s0 = await labState(page);
    if (s0.presets?.a !== "reference" || s0.presets?.b !== "s33") {
        fail(`the lab's default presets are ${JSON.stringify(s0.presets)}, expected reference and s33`);
    }
    const variants = [{ name: "reference", scenario: s0.params.a }, { name: "s33", scenario: s0.params.b }];
    const mcSpec = (n, spread, wind) => JSON.stringify({
        monte_carlo: { draws: n, spread_pct: spread, seed: 2025, wind, vary_noise: false, variants },
    });
    const smallSpecs = {
        montecarlo: mcSpec(6, 25, 0.8),
        patches: JSON.stringify({
            patches: {
                base: s0.params.a,
                patches: [
                    ["phi 0.02", { controller: { gains: { boundary_layer: 0.02 } } }],
                    ["bad dt", { dt: -1 }],
                    ["short", { duration: 5 }],
                ],
            },
        }),
    };
    const browserSimd = await page.evaluate(() => WebAssembly.validate(new Uint8Array([
        0, 0x61, 0x73, 0x6d, 1, 0, 0, 0, 1, 5, 1, 0x60, 0, 1, 0x7b, 3, 2, 1, 0,
        10, 15, 1, 13, 0, 0x44, 0, 0, 0, 0, 0, 0, 0, 0, 0xfd, 0x14, 0x0b])));
    report.figures.browser_simd128 = browserSimd;

    await check("each page's workers load the build asked for (simd128 where the browser has it, the baseline with ?nosimd)", async () => {
        const notes = [];
        for (const l of labs) {
            const before = l.wasmFetched.length;
            const r = await l.page.evaluate(({ spec }) => window.__t.runPool(spec, [0, 1, 2, 3], 2), { spec: smallSpecs.montecarlo });
            if (r.startError || r.status.error) fail(`${modeName(l.q)}: ${r.startError ?? r.status.error}`);
            const fetched = l.wasmFetched.slice(before);
            const simd = fetched.includes(simdWasm);
            const base = fetched.includes(baseWasm);
            const wantSimd = browserSimd && !/(^|&)nosimd(&|$)/.test(l.q);
            if (simd !== wantSimd || base === wantSimd) {
                fail(`${modeName(l.q)}: the workers fetched ${JSON.stringify(fetched)}; expected ${wantSimd ? simdWasm : baseWasm} only`);
            }
            l.build = wantSimd ? "simd128" : "baseline";
            notes.push(`${modeName(l.q)}: ${l.build} (${fetched.length} fetches of ${wantSimd ? simdWasm : baseWasm})`);
        }
        return `browser validates simd128: ${browserSimd}; ${notes.join("; ")}`;
    });

    // The native rows of each small spec, computed once.
    const nativeOf = {};
    const nativeRowsOf = (name, spec) => {
        if (nativeOf[name]) return nativeOf[name];
        const dir = mkdtempSync(path.join(tmpdir(), "sosmc-workers-"));
        tempDirs.push(dir);
        const file = path.join(dir, `${name}.json`);
        writeFileSync(file, spec);
        const [cmd, pre] = nativeCommand("SOSMC_NATIVE_ROWS", ["-p", "sosmc-worker", "--example", "native_rows"]);
        const r = spawnSync(cmd, [...pre, file], { cwd: root, encoding: "utf8", timeout: 600000, maxBuffer: 64 << 20 });
        if (r.status !== 0) fail(`${name}: native_rows failed (${r.status}): ${r.stderr.slice(-800)}`);
        nativeOf[name] = r.stdout;
        return r.stdout;
    };
    for (const l of labs) {
        await check(`${modeName(l.q)} (${l.build}): rows from the workers equal the main thread's and the native ones`, async () => {
            const notes = [];
            for (const [name, spec] of Object.entries(smallSpecs)) {
                const n = JSON.parse(spec).monte_carlo ? 12 : 3;
                const indices = [...Array(n).keys()];
                const res = await l.page.evaluate(async ({ spec, indices }) => {
                    const main = window.__t.core.run_rows(spec, Uint32Array.from(indices));
                    const pool = await window.__t.runPool(spec, indices, 2);
                    return { main, pool };
                }, { spec, indices });
                if (res.pool.startError) fail(`${name}: the workers did not start: ${res.pool.startError}`);
                if (res.pool.status.error) fail(`${name}: worker error: ${res.pool.status.error}`);
                sameRows(`${name}: workers vs main thread`, res.pool.rows, res.main);
                let native = "native not compared (SOSMC_E2E_NATIVE_ROWS=0)";
                if (nativeRows) {
                    sameRows(`${name}: workers vs native`, res.pool.rows, nativeRowsOf(name, spec));
                    native = "= native";
                }
                const statuses = JSON.parse(res.pool.rows).map((x) => x.row.status);
                notes.push(`${name} ${n} rows (${[...new Set(statuses)].join("/")}) ${native}, per worker ${JSON.stringify(res.pool.status.per_worker)}`);
            }
            return notes.join("; ");
        });
    }

    const bigSpec = mcSpec(draws, 10, 0);
    // The batch timed below, for a bench outside the browser (tests/e2e/bench-workers-wasm.mjs).
    mkdirSync(outDir, { recursive: true });
    writeFileSync(path.join(outDir, "workers-spec.json"), bigSpec);
    const bigIdx = [...Array(draws * 2).keys()];
    let rows2 = null;
    const speed = {};
    for (let round = 1; round <= rounds; round++) {
        for (const l of labs) {
            for (const count of [2, 1]) {
                const label = `${modeName(l.q)} (${l.build})${rounds > 1 ? `, round ${round}` : ""}: ${draws} draws × 2 variants (${bigIdx.length} runs) on ${count} worker${count > 1 ? "s" : ""}`;
                await check(label, async () => {
                    const cpu0 = rendererCpu();
                    const r = await l.page.evaluate(({ spec, indices, count }) => window.__t.runPool(spec, indices, count),
                        { spec: bigSpec, indices: bigIdx, count });
                    // The workers have ended when the pool says finished: their threads are gone.
                    const cpuS = workersCpuS(cpu0, rendererCpu());
                    if (r.startError) fail(`the workers did not start: ${r.startError}`);
                    if (r.status.error) fail(`worker error: ${r.status.error}`);
                    if (r.status.done !== bigIdx.length) fail(`${r.status.done} of ${bigIdx.length} rows`);
                    const iv = r.intervals.slice(1);
                    // The field's unit: quad-steps per second (one vehicle advanced one
                    // step), over the runs that flew the whole scenario (each duration/dt steps).
                    const stepsPerRun = Math.round(s0.params.a.duration / s0.params.a.dt);
                    const flown = JSON.parse(r.rows).filter((x) => x.row.status === "ok").length;
                    const fig = {
                        s: Number((r.ms / 1000).toFixed(2)),
                        quad_steps_per_s: Number(((flown * stepsPerRun) / (r.ms / 1000)).toPrecision(3)),
                        // Per CPU second of the workers' threads: steadier under load.
                        cpu_s: cpuS === null ? null : Number(cpuS.toFixed(2)),
                        quad_steps_per_cpu_s: cpuS ? Number(((flown * stepsPerRun) / cpuS).toPrecision(3)) : null,
                        ms_per_run_per_worker: Number(((r.ms * count) / bigIdx.length).toFixed(2)),
                        per_worker: r.status.per_worker,
                        frames: iv.length,
                        frame_interval_ms: { median: Number(median(iv).toFixed(1)), p95: Number(pct(iv, 95).toFixed(1)), max: Number(Math.max(...iv).toFixed(1)) },
                    };
                    const key = `${modeName(l.q)}/${count}`;
                    (speed[key] ??= []).push(fig);
                    // The first page's 2-worker and 1-worker figures under their old names.
                    if (l === lab && round === 1) report.figures[`workers_${count}`] = fig;
                    if (rows2 === null) rows2 = r.rows;
                    else sameRows(`${label} vs the first run`, r.rows, rows2);
                    // One late frame in a hundred is allowed: the machine may be shared.
                    const over = iv.filter((x) => x >= frameLimitMs).length;
                    fig.frames_over_limit = over;
                    // Where the late ones fell: frame number and ms since the start.
                    let at = 0;
                    fig.late_frames = iv.map((x) => { at += x; return [x, at]; })
                        .map(([x, t], i) => ({ i, ms: Number(x.toFixed(1)), at_ms: Math.round(t) }))
                        .filter((f) => f.ms >= frameLimitMs).slice(0, 10);
                    if (over > iv.length / 100) fail(`${over} of ${iv.length} frame intervals ≥ ${frameLimitMs} ms; ${JSON.stringify(fig)}`);
                    const note = `${fig.s} s (${fig.quad_steps_per_s} quad-steps/s, ${fig.quad_steps_per_cpu_s} per CPU second, ${fig.ms_per_run_per_worker} ms per run per worker, per worker ${JSON.stringify(fig.per_worker)}), ` +
                        `frame intervals median ${fig.frame_interval_ms.median} / p95 ${fig.frame_interval_ms.p95} / max ${fig.frame_interval_ms.max} ms over ${iv.length} frames, ` +
                        `${over} ≥ ${frameLimitMs} ms`;
                    // The goal holds for the lab's own settings (not for a lane count asked for).
                    const goal = !/(^|&)lanes=/.test(l.q);
                    if (goal && count === 2 && fig.s > goalS) fail(`${note}: over the ${goalS} s goal`);
                    return count === 2 ? `${note}${goal ? ` (goal ≤ ${goalS} s)` : ""}` : `${note}; same rows as the first run`;
                });
            }
        }
    }
    // Medians over the rounds, and each mode against the baseline page (?nosimd).
    const summary = {};
    for (const [key, figs] of Object.entries(speed)) {
        summary[key] = {
            quad_steps_per_s: Number(median(figs.map((f) => f.quad_steps_per_s)).toPrecision(3)),
            rounds: figs.map((f) => f.quad_steps_per_s),
            quad_steps_per_cpu_s: Number(median(figs.map((f) => f.quad_steps_per_cpu_s)).toPrecision(3)),
            cpu_rounds: figs.map((f) => f.quad_steps_per_cpu_s),
        };
    }
    for (const [key, v] of Object.entries(summary)) {
        const count = key.split("/").pop();
        const base = summary[`nosimd/${count}`];
        // The ratio of the medians, and the rounds' own ratios (modes alternate within a round).
        if (base) {
            v.vs_nosimd = Number((v.quad_steps_per_s / base.quad_steps_per_s).toFixed(2));
            v.vs_nosimd_rounds = v.rounds.map((x, i) => Number((x / base.rounds[i]).toFixed(2)));
            v.cpu_vs_nosimd = Number((v.quad_steps_per_cpu_s / base.quad_steps_per_cpu_s).toFixed(2));
            v.cpu_vs_nosimd_rounds = v.cpu_rounds.map((x, i) => Number((x / base.cpu_rounds[i]).toFixed(2)));
        }
    }
    report.figures.speed = summary;
    console.log(`speed (quad-steps/s, medians of ${rounds} round${rounds > 1 ? "s" : ""}): ` +
        Object.entries(summary).map(([k, v]) => `${k} worker(s) ${v.quad_steps_per_s}${v.vs_nosimd ? ` (${v.vs_nosimd}× nosimd)` : ""} [${v.rounds.join(", ")}], ` +
            `per CPU second ${v.quad_steps_per_cpu_s}${v.cpu_vs_nosimd ? ` (${v.cpu_vs_nosimd}× nosimd, rounds ${v.cpu_vs_nosimd_rounds.join(", ")})` : ""}`).join("; "));

    if (playback) await check("frame intervals while the lab plays back, without and with 2 workers (reported)", async () => {
        const s = await labState(page);
        const r = s.widgets?.play;
        if (!r) fail("no rectangle for the play button");
        await page.mouse.click(r.x + r.w / 2, r.y + r.h / 2);
        await page.waitForFunction(() => JSON.parse(window.sosmcLab.state()).playback.playing, null, { timeout: 10000 });
        const idle = await page.evaluate(() => new Promise((resolve) => {
            const iv = [];
            let last = performance.now();
            const t0 = last;
            const frame = (now) => {
                iv.push(now - last);
                last = now;
                if (now - t0 < 2000) requestAnimationFrame(frame);
                else resolve(iv);
            };
            requestAnimationFrame(frame);
        }));
        const busy = await page.evaluate(({ spec, indices }) => window.__t.runPool(spec, indices, 2),
            { spec: bigSpec, indices: bigIdx });
        await page.mouse.click(r.x + r.w / 2, r.y + r.h / 2);
        if (busy.status.error) fail(`worker error: ${busy.status.error}`);
        sameRows("2 workers during playback vs before", busy.rows, rows2);
        const st = (iv) => ({ median: Number(median(iv).toFixed(1)), p95: Number(pct(iv, 95).toFixed(1)), max: Number(Math.max(...iv).toFixed(1)), frames: iv.length });
        const fig = { without_workers: st(idle.slice(1)), with_2_workers: st(busy.intervals.slice(1)), s: Number((busy.ms / 1000).toFixed(2)) };
        report.figures.playback_frames = fig;
        return `playing, no workers: median ${fig.without_workers.median} / p95 ${fig.without_workers.p95} / max ${fig.without_workers.max} ms; ` +
            `playing, 400 runs on 2 workers (${fig.s} s): median ${fig.with_2_workers.median} / p95 ${fig.with_2_workers.p95} / max ${fig.with_2_workers.max} ms ` +
            "(swiftshader draws on the same 2 CPU cores as the workers)";
    });

    await check("cancel stops the workers; a refused spec is an error()", async () => {
        const r = await page.evaluate(({ spec, indices }) => window.__t.runPool(spec, indices, 2, { cancelAfter: 10 }),
            { spec: bigSpec, indices: bigIdx });
        if (r.status.error) fail(`error after cancel: ${r.status.error}`);
        if (!(r.status.done < bigIdx.length)) fail("cancel came after every run was done");
        if (r.after.done !== r.status.done) fail(`rows kept coming after cancel: ${r.status.done} → ${r.after.done}`);
        const bad = await page.evaluate((spec) => window.__t.runPool(spec, [0, 1], 2),
            JSON.stringify({ monte_carlo: { draws: 1, spread_pct: 500, seed: 1, wind: 0, vary_noise: false, variants } }));
        if (!bad.status.error) fail(`a spread of 500 % gave no error: ${JSON.stringify(bad.status)}`);
        return `cancelled at ${r.cancelledAt} rows, ${r.after.done} done after 300 ms; refused: "${bad.status.error.slice(0, 120)}"`;
    });
    for (const l of labs) {
        if (l.errors.length) fail(`console errors on the page ${modeName(l.q)}: ${l.errors.join(" | ")}`);
        await l.context.close();
    }

    await check("a worker whose script or wasm cannot load is an error(), not a hang", async () => {
        const notes = [];
        for (const [missing, q] of [["batch-worker.js", ""], [browserSimd ? simdWasm : baseWasm, ""], [baseWasm, "?nosimd"]]) {
            const l = await openLab(server.url + q);
            await installHelpers(l.page);
            // From here on (the page's own copy of the worker wasm is already loaded).
            await l.context.route(`**/${missing}`, (route) => route.fulfill({ status: 404, body: "gone" }));
            const r = await l.page.evaluate(({ spec, indices }) => Promise.race([
                window.__t.runPool(spec, indices, 2),
                new Promise((resolve) => setTimeout(() => resolve({ hung: true }), 15000)),
            ]), { spec: smallSpecs.montecarlo, indices: [0, 1, 2, 3] });
            await l.context.close();
            if (r.hung) fail(`${missing} missing: the pool neither finished nor failed in 15 s`);
            if (r.startError) { notes.push(`${missing}: start() refused: ${r.startError}`); continue; }
            if (!r.status.error) fail(`${missing} missing: no error(): ${JSON.stringify(r.status)}`);
            notes.push(`${missing} missing${q}: "${r.status.error.slice(0, 100)}"`);
        }
        return notes.join("; ");
    });

    if (warmLoads > 0) await check(`first re-run after load, with and without the warm-up (${warmLoads} loads each), beside native`, async () => {
        const nativeBefore = nativeMs();
        const out = {};
        // The two modes take turns, so that both meet the same load on the machine.
        const byMode = { nowarmup: [], warmup: [] };
        for (let i = 0; i < warmLoads; i++) {
            for (const mode of ["nowarmup", "warmup"]) {
                const l = await openLab(server.url + (mode === "nowarmup" ? "?nowarmup" : ""));
                const p = l.page;
                const start = await labState(p);
                // A person takes a moment before the first touch: so does the test.
                await p.waitForTimeout(1000);
                let warm = null;
                if (mode === "warmup") {
                    await p.waitForFunction(() => window.sosmcWarmup?.state === "done", null, { timeout: 30000 });
                    warm = await p.evaluate(() => window.sosmcWarmup);
                }
                const t = await rerunTimes(p, 0.05);
                if (l.errors.length) fail(`console errors (${mode}): ${l.errors.join(" | ")}`);
                await l.context.close();
                byMode[mode].push({ start, warm, t });
            }
        }
        for (const [mode, loads] of Object.entries(byMode)) {
            const med = (f) => Number(median(loads.map(f)).toFixed(1));
            out[mode] = {
                at_start_ms: med((x) => (x.start.sim_ms_a + x.start.sim_ms_b) / 2),
                first_ms: med((x) => x.t.first.sim),
                first_ms_each: loads.map((x) => Number(x.t.first.sim.toFixed(1))),
                first_set_wall_ms: med((x) => x.t.first.wall),
                second_ms: med((x) => x.t.steady[0].sim),
                steady_median_ms: Number(median(loads.flatMap((x) => x.t.steady.map((y) => y.sim))).toFixed(1)),
                warmup: mode === "warmup" ? {
                    cpu_ms: med((x) => x.warm.cpu_ms),
                    wall_ms: med((x) => x.warm.finished_ms - x.warm.started_ms),
                    runs: med((x) => x.warm.runs),
                    slices: med((x) => x.warm.slices),
                    first_ms_per_s: Number(median(loads.map((x) => x.warm.first_ms_per_s)).toFixed(3)),
                    last_ms_per_s: Number(median(loads.map((x) => x.warm.last_ms_per_s)).toFixed(3)),
                } : null,
            };
        }
        // The native bench before and after the page loads: the machine's load changes.
        const nativeAfter = nativeBefore && nativeMs();
        const native = nativeAfter && { ...nativeAfter, ms: (nativeBefore.ms + nativeAfter.ms) / 2, before_ms: nativeBefore.ms, after_ms: nativeAfter.ms };
        out.native = native;
        report.figures.rerun = out;
        const w = out.warmup;
        const n = out.nowarmup;
        let note = `medians: without warm-up first ${n.first_ms} ms ${JSON.stringify(n.first_ms_each)}, second ${n.second_ms}, steady ${n.steady_median_ms}; ` +
            `with warm-up (${w.warmup.cpu_ms} ms CPU over ${w.warmup.wall_ms} ms, ${w.warmup.runs} short runs) first ${w.first_ms} ms ` +
            `${JSON.stringify(w.first_ms_each)}, second ${w.second_ms}, steady ${w.steady_median_ms}; runs at start ${n.at_start_ms} / ${w.at_start_ms} ms`;
        if (!native) return `${note}; no native figure (no target/*/sosmc, no SOSMC_NATIVE_MS): ratio not checked`;
        const ratio = w.first_ms / native.ms;
        note += `; native median ${f1(native.ms)} ms (${native.from}, before ${f1(native.before_ms)} / after ${f1(native.after_ms)}): first re-run after warm-up = ${ratio.toFixed(2)} × native ` +
            `(without: ${(n.first_ms / native.ms).toFixed(2)} ×)`;
        if (warmAssert && ratio > warmRatio) fail(`${note}: over ${warmRatio} ×`);
        return `${note} (${warmAssert ? "asserted" : "not asserted"} ≤ ${warmRatio} ×)`;
    });
}

try {
    await main();
} catch (err) {
    if (!(err instanceof CheckFailed) && !report.checks.some((c) => !c.ok)) {
        tally.failed += 1;
        console.log(`FAIL harness: ${err?.stack ?? err}`);
    } else if (err instanceof CheckFailed && !report.checks.some((c) => !c.ok)) {
        tally.failed += 1;
        console.log(`FAIL ${err.message}`);
    }
} finally {
    await cleanup();
    mkdirSync(outDir, { recursive: true });
    writeFileSync(path.join(outDir, "workers-report.json"), JSON.stringify({ ...tally, ...report }, null, 2));
    console.log(`figures: ${JSON.stringify(report.figures)}`);
    console.log(`workers-e2e: ${tally.passed} passed, ${tally.failed} failed`);
    process.exitCode = tally.failed > 0 ? 1 : 0;
}
