// Browser end-to-end test of the lab's files: what only runs on wasm32.
//
//   node tests/e2e/files.e2e.mjs        (after `scripts/web --build-only`)
//
// Every path goes through the page as a user takes it: real mouse clicks on the
// File menu and the reference editor (at the rectangles the hook publishes),
// the browser's own file chooser (answered with a file, as a user picks one),
// its download events, and the clipboard. The checks:
// - "Export scenario B" downloads B's scenario, the JSON state() reports;
// - "Export trajectory A" downloads A's trajectory CSV, byte for byte the CSV
//   `sosmc run --scenario <that scenario> --csv` writes natively;
// - "Import scenario into A" through the file chooser sets A (B takes the shared
//   part, its law unchanged), and a
//   file with a misspelt field is refused, naming the field, changing nothing;
// - the reference editor's "import CSV…" through the file chooser sets the
//   shared reference to the file's samples;
// - "Copy link to this experiment" puts the page's address with this
//   experiment's hash on the clipboard, and that link reopens the same pair.
// Closing line: `files-e2e: N passed, N failed`; target/e2e/files.json.

import { spawn } from "node:child_process";
import { mkdirSync, mkdtempSync, readFileSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import {
    root, dist, outDir, viewport, fail, checker, overallGuard, distHas, haveChromium, launchLab, pageErrors,
    startServer, state, waitState, openLab, started, endAll, runChecks, nativeCommand,
} from "./harness.mjs";

/** Whole-run guard so a stuck browser can never hang CI. */
const overallTimeoutMs = Number(process.env.SOSMC_E2E_FILES_TIMEOUT_MS ?? 240000);
/** How long a download or a file chooser may take to show after its click. */
const eventTimeoutMs = 15000;

const report = { checks: [], figures: {} };
const { tally, check } = checker(report);
/** The browser context, the server and the folder of files this run writes. */
const live = started();
const cleanup = () => endAll(live);

function visible(r) {
    return r && r.w > 0 && r.h > 0 && r.x >= 0 && r.y >= 0 &&
        r.x + r.w <= viewport.width + 1 && r.y + r.h <= viewport.height + 1;
}

/** Clicks the middle of widget `name` once the hook publishes it on the page, at the same
 * place in two frames: egui lays a new popup (the File menu) out unseen in its first frame,
 * where a click does nothing. */
async function clickWidget(page, name) {
    let last = null;
    const s = await waitState(page, `the widget ${name} on the page, settled`, (x) => {
        const r = x.widgets?.[name];
        const settled = visible(r) && last && x.frames > last.frames && JSON.stringify(r) === JSON.stringify(last.rect);
        last = visible(r) ? { frames: x.frames, rect: r } : null;
        return settled;
    }, 5000);
    const r = s.widgets[name];
    await page.mouse.click(r.x + r.w / 2, r.y + r.h / 2);
}

/** JSON text with every object's keys sorted: the hook's state() has serde_json's sorted
 * maps, a downloaded file the scenario's own field order. */
function canonical(v) {
    const sort = (x) => Array.isArray(x) ? x.map(sort)
        : x && typeof x === "object" ? Object.fromEntries(Object.keys(x).sort().map((k) => [k, sort(x[k])])) : x;
    return JSON.stringify(sort(v));
}

/** Opens the File menu and clicks its item `name` (`file_export_b`, `file_copy_link`, …). */
async function fileMenu(page, name) {
    await clickWidget(page, "menu_file");
    await clickWidget(page, name);
}

/** Scrolls the left panel until widget `name` is on the page (it lies below the fold). */
async function scrollLeftPanelTo(page, name) {
    for (let i = 0; i < 60; i += 1) {
        const s = await state(page);
        if (visible(s.widgets?.[name])) return;
        await page.mouse.move(150, 500);
        await page.mouse.wheel(0, 200);
        await page.waitForTimeout(60);
    }
    fail(`scrolling the left panel never showed ${name}`);
}

/** The downloaded file's suggested name and text, for a click that offers it. */
async function download(page, click) {
    const pending = page.waitForEvent("download", { timeout: eventTimeoutMs });
    await click();
    const d = await pending;
    return { name: d.suggestedFilename(), text: readFileSync(await d.path(), "utf8") };
}

/** Answers the file chooser that `click` opens with the file at `file`. */
async function upload(page, click, file) {
    const pending = page.waitForEvent("filechooser", { timeout: eventTimeoutMs });
    await click();
    const chooser = await pending;
    if (chooser.isMultiple()) fail("the file chooser takes several files; the lab reads one");
    await chooser.setFiles(file);
}

/** `sosmc run` of this checkout's CLI ([`nativeCommand`]); exit code, or -1 when it cannot be started. */
function sosmcRun(args) {
    const [cmd, pre] = nativeCommand("SOSMC_CLI", ["-p", "sosmc-cli", "--bin", "sosmc"]);
    return new Promise((resolve) => {
        const p = spawn(cmd, [...pre, "run", ...args],
            { cwd: root, stdio: "ignore" });
        p.on("exit", resolve);
        p.on("error", () => resolve(-1));
    });
}

async function main() {
    overallGuard(overallTimeoutMs, cleanup);
    mkdirSync(outDir, { recursive: true });
    if (!distHas(tally) || !haveChromium(tally)) return;
    const workDir = mkdtempSync(path.join(tmpdir(), "sosmc-e2e-files-"));
    live.dirs.push(workDir);
    const server = await startServer();
    live.server = server;
    const context = await launchLab(path.join(workDir, "profile"));
    live.browser = context;
    await context.grantPermissions(["clipboard-read", "clipboard-write"], { origin: new URL(server.url).origin });
    const page = context.pages()[0] ?? await context.newPage();
    const consoleErrors = pageErrors(page);
    console.log(`serving ${dist} at ${server.url} (pid ${server.proc.pid}); Chromium ${context.browser()?.version() ?? ""}`);

    await check("page loads and the first frame is drawn", async () => {
        const t = await openLab(page, server.url);
        return `${Math.round(t)} ms`;
    });

    let scenarioA = null;
    await check("Export scenario B downloads B's scenario as state() reports it", async () => {
        const s = await state(page);
        const d = await download(page, () => fileMenu(page, "file_export_b"));
        if (d.name !== "sosmc-b.json") fail(`downloaded as ${d.name}`);
        let got;
        try {
            got = JSON.parse(d.text);
        } catch (err) {
            fail(`the download is not JSON (${err.message}): ${d.text.slice(0, 120)}`);
        }
        if (canonical(got) !== canonical(s.params.b)) fail("the downloaded scenario is not B's");
        if (canonical(got) === canonical(s.params.a)) fail("A and B are the same: the check could not tell them apart");
        scenarioA = s.params.a;
        return `${d.name}, ${d.text.length} bytes`;
    });

    await check("Export trajectory A downloads the CSV `sosmc run --csv` writes natively, byte for byte", async () => {
        const d = await download(page, () => fileMenu(page, "file_csv_a"));
        if (d.name !== "sosmc-a-trajectory.csv") fail(`downloaded as ${d.name}`);
        const lines = d.text.trimEnd().split("\n");
        const columns = lines[0].split(",");
        if (columns[0] !== "t" || lines[0].startsWith("#")) fail(`the first line is not the header: ${lines[0].slice(0, 80)}`);
        if (lines.length < 100) fail(`only ${lines.length - 1} rows`);
        for (const row of [lines[1], lines[lines.length - 1]]) {
            const cells = row.split(",");
            if (cells.length !== columns.length || cells.some((c) => !Number.isFinite(Number(c)))) fail(`a row that is not ${columns.length} numbers: ${row.slice(0, 120)}`);
        }
        writeFileSync(path.join(outDir, "files-a-trajectory.csv"), d.text);
        const sc = path.join(workDir, "a.json");
        const csv = path.join(workDir, "a-native.csv");
        writeFileSync(sc, JSON.stringify(scenarioA));
        const code = await sosmcRun(["--scenario", sc, "--csv", csv]);
        if (code === -1) return `${lines.length - 1} rows; native comparison skipped: the CLI could not be started`;
        if (code !== 0) fail(`sosmc run --scenario --csv exited with ${code}`);
        const native = readFileSync(csv, "utf8");
        if (native !== d.text) {
            const n = native.split("\n");
            const i = n.findIndex((l, k) => l !== lines[k]);
            fail(`differs from the native CSV at line ${i + 1}: browser "${(lines[i] ?? "").slice(0, 80)}", native "${(n[i] ?? "").slice(0, 80)}"`);
        }
        return `${lines.length - 1} rows × ${columns.length} columns, equal to the native file`;
    });

    await check("Import scenario into A through the file chooser sets A, and B's shared part, not B's law", async () => {
        const before = await state(page);
        const sc = structuredClone(before.params.a);
        sc.duration = 20;
        sc.controller.gains.boundary_layer = 0.07;
        const file = path.join(workDir, "upload-a.json");
        writeFileSync(file, JSON.stringify(sc, null, 2));
        await upload(page, () => fileMenu(page, "file_import_a"), file);
        const s = await waitState(page, "A to take the uploaded scenario", (x) => x.params.a.duration === 20);
        if (s.params.a.controller.gains.boundary_layer !== 0.07) fail(`A's Φ is ${s.params.a.controller.gains.boundary_layer}`);
        // A and B share everything but their controller: B flies the new duration with its own law.
        if (canonical(s.params.b.controller) !== canonical(before.params.b.controller)) fail("B's controller changed");
        if (s.params.b.duration !== 20) fail(`B's shared part did not follow: duration ${s.params.b.duration}`);
        if (s.notice?.text !== "Imported a scenario into A." || s.notice.error) fail(`notice ${JSON.stringify(s.notice)}`);
        if (!(s.version > before.version)) fail(`the lab's version did not move (${before.version} → ${s.version})`);
        return `A flies 20 s with Φ = 0.07, B 20 s with its own law; ${s.notice.text}`;
    });

    await check("a scenario file with a misspelt field is refused, naming it, and changes nothing", async () => {
        const before = await state(page);
        const file = path.join(workDir, "bad.json");
        writeFileSync(file, JSON.stringify({ ...before.params.a, duratoin: 5 }));
        await upload(page, () => fileMenu(page, "file_import_a"), file);
        const s = await waitState(page, "the refusal", (x) => x.notice?.error === true);
        if (!s.notice.text.includes("duratoin")) fail(`the refusal does not name the field: ${s.notice.text}`);
        if (canonical(s.params) !== canonical(before.params)) fail("the scenarios changed");
        return `"${s.notice.text.slice(0, 100)}"`;
    });

    await check("the reference editor's CSV import through the file chooser sets the shared reference", async () => {
        const rows = ["t,x,y,z,psi"];
        for (let i = 0; i <= 20; i += 1) rows.push(`${i},${(0.1 * i).toFixed(1)},0,${i === 0 ? 0 : 1},0`);
        const file = path.join(workDir, "reference.csv");
        writeFileSync(file, `${rows.join("\n")}\n`);
        await scrollLeftPanelTo(page, "reference_kind_csv");
        await clickWidget(page, "reference_kind_csv");
        await scrollLeftPanelTo(page, "reference_import_csv");
        await upload(page, () => clickWidget(page, "reference_import_csv"), file);
        const s = await waitState(page, "the samples in both scenarios",
            (x) => x.params.a.reference.path?.samples?.length === 21 && x.params.b.reference.path?.samples?.length === 21);
        const last = s.params.a.reference.path.samples[20];
        if (last.t !== 20 || last.pos[0] !== 2 || last.pos[2] !== 1) fail(`the last sample is ${JSON.stringify(last)}`);
        if (s.diverged.a || s.diverged.b) fail(`a run diverged on the new reference: ${JSON.stringify(s.outcome)}`);
        return "21 samples in A and B, both re-run";
    });

    await check("Copy link puts this experiment's link on the clipboard, and it reopens the same pair", async () => {
        await page.evaluate(() => navigator.clipboard.writeText("nothing yet"));
        await fileMenu(page, "file_copy_link");
        const s = await waitState(page, "the copy's notice", (x) => x.notice?.text === "Link copied.");
        let link = "";
        for (let i = 0; i < 50 && !link.includes("#"); i += 1) {
            link = await page.evaluate(() => navigator.clipboard.readText());
            if (!link.includes("#")) await page.waitForTimeout(100);
        }
        const want = `${server.url}#${s.hash}`;
        if (link !== want) fail(`the clipboard holds "${link.slice(0, 120)}", not "${want.slice(0, 120)}"`);
        const other = await context.newPage();
        try {
            await openLab(other, link);
            const o = await state(other);
            if (canonical(o.params) !== canonical(s.params)) fail("the link opens another pair of scenarios");
            if (o.unread_link) fail(`the link was not read whole: ${JSON.stringify(o.unread_link)}`);
        } finally {
            await other.close();
        }
        report.figures.link_chars = link.length;
        return `${link.length} characters; a new page opens A and B as they were`;
    });

    await check("no console errors", async () => {
        if (consoleErrors.length) fail(`${consoleErrors.length} console error(s):\n  ${consoleErrors.join("\n  ")}`);
    });
}

await runChecks("files-e2e", "files.json", { tally, report }, main, cleanup);
