// What the browser tests (lab, files, serve, workers) share: the paths, the
// Chromium flags this machine needs and its launch, the checks that dist/ and
// Chromium are there, the check runner with its tally, the project's static
// server (web/serve.py) on a free port, and talking to the app through its
// test hook `window.sosmcLab`.

import { spawn } from "node:child_process";
import { existsSync, mkdirSync, rmSync, writeFileSync } from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

export const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "../..");
export const dist = path.resolve(process.env.SOSMC_E2E_DIST ?? path.join(root, "dist"));
export const outDir = path.join(root, "target", "e2e");
export const chromiumPath = process.env.CHROMIUM ?? "/usr/bin/chromium";
export const viewport = { width: 1280, height: 800 };

/** Headless Chromium on a machine with no GPU and no network beyond the registries:
 * without the background-networking flags its own connections are refused many at a
 * time, and WebGL needs swiftshader. */
export const launchArgs = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader"];

/** A check's own failure (its message is the whole story; other errors print their stack). */
export class CheckFailed extends Error {}

/**
 * The command that runs one of this checkout's native binaries (the CLI `sosmc`,
 * or the worker's example `native_rows`, which `cargoArgs` name for `cargo run`):
 * the file in the environment variable `envVar` when set (scripts/test sets SOSMC_CLI and SOSMC_NATIVE_ROWS to the
 * binaries its `cargo test --workspace` built, which a `cargo run -p` of the one
 * package would compile again under its own feature set), else `cargo run`, so
 * that a stale binary left in target/ is never the one compared.
 * Returns [command, leading arguments]; a check fails (not skips) when `envVar`
 * names a file that is not there.
 */
export function nativeCommand(envVar, cargoArgs) {
    const file = process.env[envVar];
    if (file && !existsSync(file)) fail(`${envVar}=${file}: no such file (scripts/test sets it after its test step)`);
    return file ? [file, []] : ["cargo", ["run", "-q", ...cargoArgs, "--"]];
}

export function fail(msg) {
    throw new CheckFailed(msg);
}

/** The checks' tally and `report.checks`; `check(name, fn)` runs one, prints `ok` or
 * `FAIL` with its note and time, and rethrows a failure so later checks (which build
 * on it) do not run. */
export function checker(report) {
    const tally = { passed: 0, failed: 0 };
    async function check(name, fn) {
        const t0 = performance.now();
        try {
            const note = await fn();
            tally.passed += 1;
            console.log(`ok   ${name}${note ? `: ${note}` : ""} (${Math.round(performance.now() - t0)} ms)`);
            report.checks.push({ name, ok: true, note: note ?? null });
        } catch (err) {
            tally.failed += 1;
            const msg = err instanceof CheckFailed ? err.message : (err?.stack ?? String(err));
            console.log(`FAIL ${name}: ${msg}`);
            report.checks.push({ name, ok: false, error: msg });
            throw err;
        }
    }
    return { tally, check };
}

/** Starts web/serve.py on a free port over `dir` (dist/ unless told); resolves to { proc, url, host, port }. */
export function startServer(dir = dist) {
    return new Promise((resolve, reject) => {
        const proc = spawn("python3", [path.join(root, "web/serve.py"), "--port", "0",
            "--dir", dir, "--quiet"], { stdio: ["ignore", "pipe", "pipe"] });
        let out = "";
        let errText = "";
        const timer = setTimeout(() => reject(new Error(`server printed no URL in 10 s: ${errText}`)), 10000);
        proc.stdout.on("data", (d) => {
            out += d;
            const m = out.match(/serving (http:\/\/127\.0\.0\.1:(\d+)\/)/);
            if (m) {
                clearTimeout(timer);
                resolve({ proc, url: m[1], host: "127.0.0.1", port: Number(m[2]) });
            }
        });
        proc.stderr.on("data", (d) => { errText += d; });
        proc.on("exit", (code) => {
            clearTimeout(timer);
            reject(new Error(`server exited (${code}) before serving: ${errText}`));
        });
    });
}

/** Stops a server this test started (by its own PID; nothing else is touched). */
export function stopServer(server) {
    if (server?.proc) {
        try { process.kill(server.proc.pid, "SIGTERM"); } catch { /* already gone */ }
    }
}

/** Ends the whole run (after `cleanup`) once it has taken `ms`, so a stuck browser
 * can never hang CI. */
export function overallGuard(ms, cleanup) {
    const guard = setTimeout(async () => {
        console.log(`FAIL the whole run took longer than ${ms} ms`);
        await cleanup();
        process.exit(1);
    }, ms);
    guard.unref();
    return guard;
}

/** What a test starts and must end however it fails: a browser (or persistent
 * context), the static server, temporary folders. */
export function started() {
    return { browser: null, server: null, dirs: [] };
}

/** Ends everything in `s` (see `started`), each once. */
export async function endAll(s) {
    if (s.browser) {
        await s.browser.close().catch(() => {});
        s.browser = null;
    }
    if (s.server) {
        stopServer(s.server);
        s.server = null;
    }
    for (const d of s.dirs.splice(0)) rmSync(d, { recursive: true, force: true });
}

/** Runs `main`, then always `cleanup`; writes target/e2e/`file` (the tally, the checks and
 * figures) and prints `label: N passed, N failed`; the exit code is 1 on any failure. */
export async function runChecks(label, file, { tally, report }, main, cleanup) {
    try {
        await main();
    } catch (err) {
        if (!(err instanceof CheckFailed) && !report.checks.some((c) => !c.ok)) {
            tally.failed += 1;
            console.log(`FAIL harness: ${err?.stack ?? err}`);
        }
    } finally {
        await cleanup();
        mkdirSync(outDir, { recursive: true });
        writeFileSync(path.join(outDir, file), JSON.stringify({ ...tally, ...report }, null, 2));
        if (Object.keys(report.figures).length) console.log(`figures: ${JSON.stringify(report.figures)}`);
        console.log(`${label}: ${tally.passed} passed, ${tally.failed} failed`);
        process.exitCode = tally.failed > 0 ? 1 : 0;
    }
}

/** The first of `files` (paths inside dist/) that is missing, or null. */
export function missingFromDist(files) {
    return files.find((f) => !existsSync(path.join(dist, f))) ?? null;
}

/** What a test of the lab's page needs in dist/. */
export const pageFiles = ["index.html", "pkg/sosmc_app_bg.wasm"];

/** Whether dist/ holds `files`; if not, prints the FAIL line with the way out and counts it. */
export function distHas(tally, files = pageFiles) {
    const missing = missingFromDist(files);
    if (missing) {
        console.log(`FAIL no ${missing} in ${dist}: run scripts/web --build-only first`);
        tally.failed += 1;
        return false;
    }
    return true;
}

/** Whether Chromium is at `chromiumPath`; if not, prints the FAIL line and counts it. */
export function haveChromium(tally) {
    if (!existsSync(chromiumPath)) {
        console.log(`FAIL no Chromium at ${chromiumPath}: run scripts/install-deps`);
        tally.failed += 1;
        return false;
    }
    return true;
}

/** Headless Chromium with this machine's flags and a profile in `profileDir`, the
 * viewport at scale 1, downloads accepted (the File menu's, the report's). */
export function launchLab(profileDir) {
    return chromium.launchPersistentContext(profileDir, {
        executablePath: chromiumPath,
        headless: true,
        args: launchArgs,
        viewport,
        deviceScaleFactor: 1,
        acceptDownloads: true,
    });
}

/** Headless Chromium with this machine's flags and no profile of its own. */
export function launchBrowser() {
    return chromium.launch({ executablePath: chromiumPath, headless: true, args: launchArgs });
}

/** The page's console errors and uncaught exceptions, gathered into the array returned. */
export function pageErrors(page) {
    const errors = [];
    page.on("console", (msg) => {
        if (msg.type() === "error") errors.push(msg.text());
    });
    page.on("pageerror", (err) => errors.push(`uncaught: ${err.message}`));
    return errors;
}

// --- talking to the app --------------------------------------------------------

/** How long a page may take to publish its hook and draw its first frame. */
export const hookTimeoutMs = Number(process.env.SOSMC_E2E_HOOK_TIMEOUT_MS ?? 20000);

export async function state(page) {
    const raw = await page.evaluate(() => window.sosmcLab.state());
    try {
        return JSON.parse(raw);
    } catch (err) {
        fail(`state() did not return JSON (${err.message}): ${String(raw).slice(0, 200)}`);
    }
}

export async function setParams(page, patch) {
    const raw = await page.evaluate((p) => window.sosmcLab.set(p), JSON.stringify(patch));
    try {
        return JSON.parse(raw);
    } catch (err) {
        fail(`set() did not return JSON (${err.message}): ${String(raw).slice(0, 200)}`);
    }
}

/** Polls state() until `pred(state)` holds; returns that state. */
export async function waitState(page, what, pred, timeoutMs = 10000) {
    const t0 = Date.now();
    let last = null;
    while (Date.now() - t0 < timeoutMs) {
        last = await state(page);
        if (pred(last)) return last;
        // egui repaints on input: a mouse move in a corner nudges it.
        await page.mouse.move(2 + (Date.now() % 5), 2);
        await page.waitForTimeout(50);
    }
    fail(`timed out after ${timeoutMs} ms waiting for ${what}; last state: ${JSON.stringify(brief(last))}`);
}

/** A state without its bulky parts (parameters, widgets), for failure messages. */
export function brief(s) {
    if (!s) return s;
    const { params, widgets, ...rest } = s;
    return rest;
}

/** Navigates and waits for the hook's first drawn frame; returns ms since navigation start. */
export async function openLab(page, url) {
    await page.goto(url, { waitUntil: "load" });
    const deadline = Date.now() + hookTimeoutMs;
    while (Date.now() < deadline) {
        const probe = await page.evaluate(() => {
            const panic = document.getElementById("panic_message");
            const panicText = panic && panic.textContent.trim();
            if (panicText) return { panic: panicText };
            if (!window.sosmcLab || typeof window.sosmcLab.state !== "function") return { hook: false };
            const s = JSON.parse(window.sosmcLab.state());
            return { hook: true, ready: s.ready && s.frames > 0, t: performance.now() };
        });
        if (probe.panic) fail(`the page shows an error: ${probe.panic}`);
        if (probe.ready) {
            // Sharper than this poll: wait for the first frame on the page's own clock.
            return probe.t;
        }
        await page.waitForTimeout(probe.hook ? 10 : 50);
    }
    const hook = await page.evaluate(() => typeof window.sosmcLab);
    if (hook === "undefined") {
        fail(`window.sosmcLab is missing ${hookTimeoutMs} ms after load: the app does not export ` +
            "its test hook (is crates/sosmc-app still a placeholder, or did init() fail?)");
    }
    fail(`state() never reported ready with frames > 0 within ${hookTimeoutMs} ms`);
}
