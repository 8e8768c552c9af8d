// What the three browser tests (lab, serve, workers) share: the paths, the
// Chromium flags this machine needs, the check runner with its tally, and the
// project's static server (web/serve.py) on a free port.

import { spawn } from "node:child_process";
import { existsSync } from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";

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

/** Starts web/serve.py on a free port over dist/; resolves to { proc, url, host, port }. */
export function startServer() {
    return new Promise((resolve, reject) => {
        const proc = spawn("python3", [path.join(root, "web/serve.py"), "--port", "0",
            "--dir", dist, "--quiet"], { stdio: ["ignore", "pipe", "pipe"] });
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

/** The first of `files` (paths inside dist/) that is missing, or null. */
export function missingFromDist(files) {
    return files.find((f) => !existsSync(path.join(dist, f))) ?? null;
}
