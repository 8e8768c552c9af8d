// End-to-end test of the web delivery: the precompressed copies in dist/, the
// server that sends them (web/serve.py), and where the page's load time goes.
//
//   node tests/e2e/serve.e2e.mjs        (after `scripts/web --build-only`)
//
// 1. Over plain HTTP (node:http, which adds no Accept-Encoding of its own), for
//    every file of dist/ that has a `.br` or `.gz` copy beside it: a request that
//    takes br (or gzip) gets `Content-Encoding: br` (gzip), the file's own
//    Content-Type, `Vary: Accept-Encoding`, a body smaller than the file that
//    decompresses to the file's exact bytes; a request that takes neither (no
//    header, `identity`, `br;q=0, gzip;q=0`) gets the raw bytes and no
//    Content-Encoding.
// 2. In Debian's Chromium (headless, the launch of lab.e2e.mjs), a few cold loads,
//    each in a new browser context: what the browser asked for and got, and where
//    the time to the first frame goes (Resource Timing, a wrapper around
//    WebAssembly.instantiate*, the hook's first frame). Reported against the
//    1.5 s goal, not enforced (the machine may be loaded).
// 3. The sim time of re-runs of the paper run after warm-up (median of
//    SOSMC_E2E_SIM_CHANGES changes of Φ on both sides, each a full re-run of A and B).
//
// SOSMC_E2E_URL=http://127.0.0.1:PORT/ points the same checks at another server
// already serving dist/ (e.g. nginx with gzip_static/brotli_static, README) instead
// of starting web/serve.py; the checks peculiar to serve.py are then skipped.
//
// Each check prints one line; the first failure stops the run. Closing line:
// `serve-e2e: N passed, N failed`. Writes target/e2e/serve-report.json.

import { mkdirSync, readdirSync, readFileSync, statSync, writeFileSync } from "node:fs";
import http from "node:http";
import path from "node:path";
import zlib from "node:zlib";
import { dist, outDir, viewport, fail, checker, overallGuard, distHas, haveChromium, launchBrowser, endAll, startServer as startLocalServer, runChecks } from "./harness.mjs";

const loads = Number(process.env.SOSMC_E2E_LOADS ?? 3);
const simChanges = Number(process.env.SOSMC_E2E_SIM_CHANGES ?? 12);
const firstFrameGoalMs = 1500;
const hookTimeoutMs = Number(process.env.SOSMC_E2E_HOOK_TIMEOUT_MS ?? 20000);
const overallTimeoutMs = Number(process.env.SOSMC_E2E_TIMEOUT_MS ?? 180000);
/** Files that must have both precompressed copies. */
const mustCompress = ["index.html", "pkg/sosmc_app.js", "pkg/sosmc_app_bg.wasm"];
const externalUrl = process.env.SOSMC_E2E_URL ?? null;
/** The Content-Type each kind must keep when compressed (serve.py's exactly; any JS/HTML type elsewhere). */
const contentTypes = externalUrl
    ? { ".html": /^text\/html(;|$)/, ".js": /^(text|application)\/javascript(;|$)/, ".wasm": /^application\/wasm$/ }
    : { ".html": /^text\/html; charset=utf-8$/, ".js": /^text\/javascript$/, ".wasm": /^application\/wasm$/ };

const report = { checks: [], figures: {}, loads: [] };
const { tally, check } = checker(report);
let server = null;
let browser = null;

// --- the server under test ------------------------------------------------------

function startServer() {
    if (externalUrl) {
        const u = new URL(externalUrl);
        return Promise.resolve({ proc: null, url: u.href, host: u.hostname, port: Number(u.port || 80) });
    }
    return startLocalServer();
}

/** Ends the browser and the server (the harness's `endAll`). */
async function cleanup() {
    await endAll({ browser, server, dirs: [] });
    browser = null;
    server = null;
}

/** One request; resolves to { status, headers, body } with the body's bytes as sent. */
function request(urlPath, { method = "GET", headers = {} } = {}) {
    return new Promise((resolve, reject) => {
        const req = http.request({ host: server.host, port: server.port, path: urlPath, method, headers,
            agent: false }, (res) => {
            const chunks = [];
            res.on("data", (c) => chunks.push(c));
            res.on("end", () => resolve({ status: res.statusCode, headers: res.headers, body: Buffer.concat(chunks) }));
            res.on("error", reject);
        });
        req.on("error", reject);
        req.setTimeout(10000, () => req.destroy(new Error(`no answer in 10 s for ${urlPath}`)));
        req.end();
    });
}

// --- dist/ ------------------------------------------------------------------------

function listFiles(dir, prefix = "") {
    const out = [];
    for (const e of readdirSync(dir, { withFileTypes: true })) {
        const rel = prefix ? `${prefix}/${e.name}` : e.name;
        if (e.isDirectory()) out.push(...listFiles(path.join(dir, e.name), rel));
        else out.push(rel);
    }
    return out.sort();
}

function decode(coding, body) {
    if (coding === "br") return zlib.brotliDecompressSync(body);
    if (coding === "gzip") return zlib.gunzipSync(body);
    fail(`unexpected coding ${coding}`);
}

function urlOf(rel) {
    return rel === "index.html" ? "/" : `/${rel}`;
}

const mb = (n) => `${(n / 1e6).toFixed(2)} MB`;

function median(xs) {
    const s = [...xs].sort((a, b) => a - b);
    const n = s.length;
    if (!n) return null;
    return n % 2 ? s[(n - 1) / 2] : (s[n / 2 - 1] + s[n / 2]) / 2;
}

// --- the browser ------------------------------------------------------------------

/** Runs in the page before its scripts: timestamps of the wasm steps and of the hook. */
function pageProbe() {
    const t = (window.__sosmcLoad = { instantiate: [], hook_ms: null, loading_hidden_ms: null, first_frame_ms: null, long_tasks: [] });
    // Main-thread tasks over 50 ms: where the page is busy rather than waiting.
    try {
        new PerformanceObserver((list) => {
            for (const e of list.getEntries()) t.long_tasks.push([Math.round(e.startTime), Math.round(e.duration)]);
        }).observe({ type: "longtask", buffered: true });
    } catch { /* no Long Tasks API */ }
    for (const name of ["instantiateStreaming", "instantiate", "compileStreaming"]) {
        const orig = WebAssembly[name];
        if (typeof orig !== "function") continue;
        WebAssembly[name] = function (...args) {
            const rec = { fn: name, start_ms: performance.now(), end_ms: null };
            t.instantiate.push(rec);
            const p = orig.apply(this, args);
            p.then(() => { rec.end_ms = performance.now(); }, () => { rec.end_ms = -1; });
            return p;
        };
    }
    let hook;
    Object.defineProperty(window, "sosmcLab", {
        configurable: true,
        get() { return hook; },
        set(v) {
            hook = v;
            if (t.hook_ms === null) t.hook_ms = performance.now();
            const poll = () => {
                try {
                    const s = JSON.parse(hook.state());
                    if (s.ready && s.frames > 0) {
                        t.first_frame_ms = performance.now();
                        t.first_frame_ms_app = s.frame_ms;
                        t.first_sim_ms = { a: s.sim_ms_a, b: s.sim_ms_b };
                        return;
                    }
                } catch { /* not yet */ }
                requestAnimationFrame(poll);
            };
            requestAnimationFrame(poll);
        },
    });
    document.addEventListener("DOMContentLoaded", () => {
        const el = document.getElementById("loading_text");
        if (!el) return;
        new MutationObserver(() => {
            if (t.loading_hidden_ms === null && el.style.display === "none") t.loading_hidden_ms = performance.now();
        }).observe(el, { attributes: true, attributeFilter: ["style"] });
    });
}

async function coldLoad(i) {
    const context = await browser.newContext({ viewport, deviceScaleFactor: 1 });
    const page = await context.newPage();
    const errors = [];
    page.on("console", (msg) => { if (msg.type() === "error") errors.push(msg.text()); });
    page.on("pageerror", (err) => errors.push(`uncaught: ${err.message}`));
    const asked = {};
    const got = {};
    page.on("request", async (req) => {
        const h = await req.allHeaders().catch(() => req.headers());
        asked[new URL(req.url()).pathname] = h["accept-encoding"] ?? null;
    });
    page.on("response", async (res) => {
        const h = await res.allHeaders().catch(() => res.headers());
        got[new URL(res.url()).pathname] = { status: res.status(), encoding: h["content-encoding"] ?? null, type: h["content-type"] ?? null };
    });
    await page.addInitScript(pageProbe);
    await page.goto(server.url, { waitUntil: "load" });
    await page.waitForFunction(() => window.__sosmcLoad.first_frame_ms !== null ||
        (document.getElementById("panic_message")?.textContent ?? "").trim() !== "", null, { timeout: hookTimeoutMs });
    const panic = await page.evaluate(() => (document.getElementById("panic_message")?.textContent ?? "").trim());
    if (panic) fail(`load ${i}: the page shows an error: ${panic}`);
    const m = await page.evaluate(() => {
        const nav = performance.getEntriesByType("navigation")[0];
        const res = Object.fromEntries(performance.getEntriesByType("resource").map((e) => [new URL(e.name).pathname, {
            start_ms: e.startTime, response_start_ms: e.responseStart, end_ms: e.responseEnd,
            transfer: e.transferSize, encoded: e.encodedBodySize, decoded: e.decodedBodySize,
        }]));
        return { nav: { response_end_ms: nav.responseEnd, dom_content_loaded_ms: nav.domContentLoadedEventEnd, load_ms: nav.loadEventEnd,
            encoded: nav.encodedBodySize, decoded: nav.decodedBodySize }, res, probe: window.__sosmcLoad };
    });
    await context.close();
    if (errors.length) fail(`load ${i}: console errors:\n  ${errors.join("\n  ")}`);
    return { asked, got, ...m };
}

/** The load's phases, ms since navigation start, rounded. */
function breakdown(l) {
    const js = l.res["/pkg/sosmc_app.js"] ?? {};
    const wasm = l.res["/pkg/sosmc_app_bg.wasm"] ?? {};
    const inst = l.probe.instantiate.find((r) => r.fn === "instantiateStreaming") ?? l.probe.instantiate[0] ?? {};
    const r = (v) => (typeof v === "number" ? Math.round(v) : null);
    return {
        html_ms: r(l.nav.response_end_ms),
        js_fetched_ms: r(js.end_ms),
        wasm_fetch_start_ms: r(wasm.start_ms),
        wasm_fetched_ms: r(wasm.end_ms),
        instantiate_call_ms: r(inst.start_ms),
        instantiated_ms: r(inst.end_ms),
        hook_ms: r(l.probe.hook_ms),
        app_started_ms: r(l.probe.loading_hidden_ms),
        first_frame_ms: r(l.probe.first_frame_ms),
        first_frame_build_ms: l.probe.first_frame_ms_app,
        first_sim_ms: l.probe.first_sim_ms,
        long_tasks_ms: l.probe.long_tasks,
        wasm_bytes: { transfer: wasm.transfer, encoded: wasm.encoded, decoded: wasm.decoded },
        wasm_encoding: l.got["/pkg/sosmc_app_bg.wasm"]?.encoding ?? null,
        browser_accept_encoding: l.asked["/pkg/sosmc_app_bg.wasm"] ?? null,
    };
}

// --- the test -------------------------------------------------------------------------

async function main() {
    overallGuard(overallTimeoutMs, cleanup);

    mkdirSync(outDir, { recursive: true });
    if (!distHas(tally)) return;
    server = await startServer();
    console.log(externalUrl ? `checking ${server.url} against ${dist}` : `serving ${dist} at ${server.url} (pid ${server.proc.pid})`);

    const files = listFiles(dist);
    const originals = files.filter((f) => !/\.(br|gz)$/.test(f));
    const compressed = originals.filter((f) => files.includes(`${f}.br`) || files.includes(`${f}.gz`));

    await check("dist/ has br and gzip copies of the page, the JS and the wasm", async () => {
        const missing = mustCompress.flatMap((f) => [`${f}.br`, `${f}.gz`]).filter((f) => !files.includes(f));
        if (missing.length) fail(`missing in ${dist}: ${missing.join(", ")}`);
        const orphans = files.filter((f) => /\.(br|gz)$/.test(f) && !files.includes(f.replace(/\.(br|gz)$/, "")));
        if (orphans.length) fail(`copies without their file: ${orphans.join(", ")}`);
        const sizes = {};
        for (const f of ["raw", "gz", "br"]) sizes[f] = 0;
        for (const f of originals) {
            const raw = statSync(path.join(dist, f)).size;
            sizes.raw += raw;
            sizes.gz += files.includes(`${f}.gz`) ? statSync(path.join(dist, `${f}.gz`)).size : raw;
            sizes.br += files.includes(`${f}.br`) ? statSync(path.join(dist, `${f}.br`)).size : raw;
        }
        report.figures.site_bytes = sizes;
        return `whole site ${mb(sizes.raw)} raw, ${mb(sizes.gz)} gzip, ${mb(sizes.br)} brotli (${compressed.length} files with copies)`;
    });

    for (const rel of compressed) {
        const raw = readFileSync(path.join(dist, rel));
        const ext = path.extname(rel);
        const wantType = contentTypes[ext];
        await check(`${urlOf(rel)}: compressed when asked, raw when not`, async () => {
            const cases = [
                { ae: "gzip, deflate, br, zstd", want: files.includes(`${rel}.br`) ? "br" : "gzip" },
                { ae: "br", want: files.includes(`${rel}.br`) ? "br" : null },
                { ae: "gzip", want: files.includes(`${rel}.gz`) ? "gzip" : null },
                { ae: "br;q=0, gzip", want: files.includes(`${rel}.gz`) ? "gzip" : null },
                // serve.py follows the q-values; nginx's brotli_static takes br whenever q > 0.
                { ae: "gzip;q=0.5, br;q=0.2", want: files.includes(`${rel}.gz`) ? "gzip" : "br", also: externalUrl ? ["br"] : [] },
                { ae: undefined, want: null },
                { ae: "identity", want: null },
                { ae: "br;q=0, gzip;q=0", want: null },
                { ae: "deflate", want: null },
            ];
            const notes = [];
            for (const c of cases) {
                const headers = c.ae === undefined ? {} : { "Accept-Encoding": c.ae };
                const res = await request(urlOf(rel), { headers });
                const label = `Accept-Encoding ${c.ae === undefined ? "(none)" : `"${c.ae}"`}`;
                if (res.status !== 200) fail(`${label}: HTTP ${res.status}`);
                const enc = res.headers["content-encoding"] ?? null;
                if (enc !== c.want && !(c.also ?? []).includes(enc)) fail(`${label}: Content-Encoding ${enc}, expected ${c.want ?? "none"}`);
                if (wantType && !wantType.test(res.headers["content-type"] ?? "")) {
                    fail(`${label}: Content-Type ${res.headers["content-type"]}, expected ${wantType}`);
                }
                if (res.headers.vary?.toLowerCase() !== "accept-encoding") fail(`${label}: Vary is ${res.headers.vary}, expected Accept-Encoding`);
                if (Number(res.headers["content-length"]) !== res.body.length) {
                    fail(`${label}: Content-Length ${res.headers["content-length"]} but ${res.body.length} bytes came`);
                }
                if (enc) {
                    if (!(res.body.length < raw.length)) fail(`${label}: ${enc} body ${res.body.length} bytes is not smaller than the raw ${raw.length}`);
                    const back = decode(enc, res.body);
                    if (!back.equals(raw)) fail(`${label}: the ${enc} body does not decompress to the file's bytes`);
                    if (!notes.some((n) => n.startsWith(enc))) notes.push(`${enc} ${res.body.length}`);
                } else if (!res.body.equals(raw)) {
                    fail(`${label}: the raw body differs from the file (${res.body.length} vs ${raw.length} bytes)`);
                }
            }
            const head = await request(urlOf(rel), { method: "HEAD", headers: { "Accept-Encoding": "br, gzip" } });
            if (head.status !== 200 || head.body.length !== 0) fail(`HEAD: HTTP ${head.status}, ${head.body.length} body bytes`);
            if (head.headers["content-encoding"] !== cases[0].want) fail(`HEAD: Content-Encoding ${head.headers["content-encoding"]}`);
            return `raw ${raw.length}, ${notes.join(", ")} bytes; ${cases.length} Accept-Encoding cases + HEAD`;
        });
    }

    if (!externalUrl) await check("a file without copies and a missing file are served as before", async () => {
        const res = await request("/pkg/", { headers: { "Accept-Encoding": "br, gzip" } });
        if (res.status !== 200 || res.headers["content-encoding"]) fail(`directory listing: HTTP ${res.status}, Content-Encoding ${res.headers["content-encoding"]}`);
        const missing = await request("/no-such-file.wasm", { headers: { "Accept-Encoding": "br, gzip" } });
        if (missing.status !== 404) fail(`a missing file answered HTTP ${missing.status}`);
        const redirect = await request("/pkg", { headers: { "Accept-Encoding": "br" } });
        if (redirect.status !== 301) fail(`/pkg answered HTTP ${redirect.status}, expected the 301 to /pkg/`);
        return "listing 200 raw, missing 404, /pkg → 301";
    });

    if (!haveChromium(tally)) return;
    browser = await launchBrowser();
    console.log(`Chromium ${browser.version()}`);

    await check(`${loads} cold loads in Chromium: encoding and where the time to the first frame goes`, async () => {
        for (let i = 1; i <= loads; i++) {
            const l = await coldLoad(i);
            const b = breakdown(l);
            report.loads.push(b);
            console.log(`     load ${i}: ${JSON.stringify(b)}`);
            if (!b.first_frame_ms) fail(`load ${i}: no first frame`);
            const accepts = accepted(b.browser_accept_encoding);
            const want = accepts.includes("br") ? "br" : accepts.includes("gzip") ? "gzip" : null;
            if (b.wasm_encoding !== want) {
                fail(`load ${i}: the browser asked for "${b.browser_accept_encoding}" and got the wasm with Content-Encoding ${b.wasm_encoding}`);
            }
        }
        const keys = ["html_ms", "js_fetched_ms", "wasm_fetch_start_ms", "wasm_fetched_ms", "instantiate_call_ms",
            "instantiated_ms", "hook_ms", "app_started_ms", "first_frame_ms"];
        const med = Object.fromEntries(keys.map((k) => [k, median(report.loads.map((b) => b[k]).filter((v) => v !== null))]));
        report.figures.load_median_ms = med;
        report.figures.first_frame_median_ms = med.first_frame_ms;
        const enc = report.loads[0].wasm_encoding;
        const goal = med.first_frame_ms <= firstFrameGoalMs ? "within" : "OVER";
        return `first frame median ${med.first_frame_ms} ms (${goal} the ${firstFrameGoalMs} ms goal); ` +
            `html ${med.html_ms}, js ${med.js_fetched_ms}, wasm fetched ${med.wasm_fetched_ms} (${enc ?? "raw"}, ` +
            `${mb(report.loads[0].wasm_bytes.encoded)} over the wire), compiled+instantiated ${med.instantiated_ms}, ` +
            `app started ${med.app_started_ms}, first frame ${med.first_frame_ms} ms after navigation start`;
    });

    if (simChanges > 0) {
        await check(`sim time of ${simChanges} re-runs of both sides after warm-up`, async () => {
            const context = await browser.newContext({ viewport, deviceScaleFactor: 1 });
            const page = await context.newPage();
            await page.goto(server.url, { waitUntil: "load" });
            await page.waitForFunction(() => {
                try { return JSON.parse(window.sosmcLab.state()).frames > 0; } catch { return false; }
            }, null, { timeout: hookTimeoutMs });
            const samples = [];
            const warmup = 4;
            for (let i = 0; i < warmup + simChanges; i++) {
                const before = JSON.parse(await page.evaluate(() => window.sosmcLab.state()));
                const phi = Number((0.05 + 1e-4 * (i + 1)).toFixed(6));
                const res = JSON.parse(await page.evaluate((p) => window.sosmcLab.set(p),
                    JSON.stringify({ both: { controller: { gains: { boundary_layer: phi } } } })));
                if (res.ok !== true) fail(`set() refused Φ = ${phi}: ${JSON.stringify(res)}`);
                const t0 = Date.now();
                let s = before;
                while (Date.now() - t0 < 10000) {
                    await page.mouse.move(2 + (i % 5), 2);
                    s = JSON.parse(await page.evaluate(() => window.sosmcLab.state()));
                    if (s.params?.a?.controller?.gains?.boundary_layer === phi &&
                        s.params?.b?.controller?.gains?.boundary_layer === phi &&
                        JSON.stringify(s.metrics) !== JSON.stringify(before.metrics)) break;
                    await page.waitForTimeout(20);
                }
                if (s.params?.b?.controller?.gains?.boundary_layer !== phi) fail(`Φ = ${phi} never showed in state()`);
                if (i >= warmup) samples.push(s.sim_ms_a, s.sim_ms_b);
            }
            await context.close();
            const med = median(samples);
            report.figures.sim_ms_rerun = { median: med, min: Math.min(...samples), max: Math.max(...samples), n: samples.length };
            return `median ${med.toFixed(1)} ms, min ${Math.min(...samples).toFixed(1)}, max ${Math.max(...samples).toFixed(1)} (${samples.length} runs)`;
        });
    }
}

/** The codings an Accept-Encoding header takes (q > 0), lower-case. */
function accepted(header) {
    return (header ?? "").split(",")
        .map((part) => part.split(";").map((f) => f.trim()))
        .filter(([coding, ...params]) => coding && !params.some((p) => /^q=0(\.0*)?$/i.test(p)))
        .map(([coding]) => coding.toLowerCase());
}

await runChecks("serve-e2e", "serve-report.json", { tally, report }, main, cleanup);
