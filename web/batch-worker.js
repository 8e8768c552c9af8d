// A web worker that runs batch rows of the SOSMC core (a module worker:
// `new Worker("./batch-worker.js", { type: "module" })`).
//
// It loads the core's small wasm (crates/sosmc-worker, built by scripts/web twice:
// worker/sosmc_worker_simd.js + _bg.wasm with wasm simd128, which flies a batch's
// runs two at a time in lockstep, and worker/sosmc_worker.js + _bg.wasm, the
// baseline build, one run at a time), parses the batch spec once, and runs the
// indices it is given a group at a time (one lockstep group, or one run), yielding
// between two groups so that a cancel (or more work) is read at once.
//
// Which build: wasm has no run-time feature test inside a module (a module with a
// simd128 instruction anywhere does not compile where simd128 is missing), so the
// browser is asked whether it validates a tiny simd128 module (SIMD_PROBE); the
// simd build where it does, the baseline build where not. The same rows either way,
// bit for bit (tests/e2e/workers.e2e.mjs). This script's own address may say:
//   ?nosimd     the baseline build even where simd128 is there (the lab passes its
//               page address's query on: `index.html?nosimd` tests the page without it)
//   ?lanes=N    fly N runs at a time in lockstep (1: one at a time; default: the
//               build's own, `lanes()`: 2 with simd128, 1 without)
//
// Messages in (from the page):
//   { type: "spec", spec: "<serde JSON of sosmc::batch::Spec>" }
//   { type: "runs", indices: [k, ...] }     more runs for its queue ([] = no more)
//   { type: "cancel" }                      drop the queue; nothing more is posted but "cancelled"
//   { type: "optimise", problem: "<serde JSON of sosmc::optimize::Problem>" }
//                                           run the optimiser (blocking this worker until it
//                                           ends; the page terminates the worker to stop it)
//   { type: "report" }                      start the paper's report (sosmc_worker::ReportBuild:
//                                           everything but its robustness set, blocking this
//                                           worker; the page terminates the worker to cancel it)
//   { type: "report-rows", rows: "<JSON array of encode_row objects>" }
//                                           the robustness set's rows (run by the page's pool):
//                                           write the report
// Messages out:
//   { type: "ready", runs, version, simd128, lanes }
//                                           the wasm is loaded and the spec parsed
//                                           (simd128: which build; lanes: runs per group)
//   { type: "row", index, row, ms }         run `index` done: `row` is its text
//                                           (sosmc_worker::encode_row), `ms` its time
//   { type: "need", queued }                its queue is running low: send more runs
//   { type: "error", message, index? }      the wasm or the spec failed, or a run threw
//   { type: "cancelled" }
//   { type: "eval", eval }                  one optimiser evaluation (sosmc_worker::encode_eval)
//   { type: "optimised", done }             the search ended: `{"runs", "stopped"}`
//   { type: "progress", fraction, what, runs } the report's stage (and runs flown so far)
//   { type: "report-spec", spec }           the robustness set's batch for the page's pool
//   { type: "report", report }              the report is built: sosmc_worker::report_text's JSON

// A module of one function, `() -> v128` (f64x2.splat of 0.0): valid only where
// the browser has wasm simd128.
const SIMD_PROBE = new Uint8Array([
    0x00, 0x61, 0x73, 0x6d, 0x01, 0x00, 0x00, 0x00, // "\0asm", version 1
    0x01, 0x05, 0x01, 0x60, 0x00, 0x01, 0x7b,       // types: () -> v128
    0x03, 0x02, 0x01, 0x00,                         // one function of type 0
    0x0a, 0x0f, 0x01, 0x0d, 0x00,                   // its code, no locals:
    0x44, 0, 0, 0, 0, 0, 0, 0, 0,                   //   f64.const 0
    0xfd, 0x14, 0x0b,                               //   f64x2.splat, end
]);
const query = new URL(self.location.href).searchParams;
const simd = !query.has("nosimd") && WebAssembly.validate(SIMD_PROBE);
const lanesAsked = Math.max(0, Math.floor(Number(query.get("lanes") ?? 0)) || 0);

let core = null;       // the wasm module's exports (BatchRunner, ...)
let lanes = 1;         // runs per group
let runner = null;
let failed = false;
const queue = [];
let needed = false;    // a "need" is outstanding
let noMore = false;    // the page said there is no more work
let lastChunk = 1;     // the size of the last chunk the page sent
let pumping = false;
let report = null;     // the report being built (a ReportBuild), between "report" and "report-rows"

// The handler is in place before the wasm loads (a message that arrives during
// the load waits on `loaded`, it is not lost).
const loaded = import(simd ? "./worker/sosmc_worker_simd.js" : "./worker/sosmc_worker.js")
    .then(async (m) => {
        await m.default();
        core = m;
        lanes = lanesAsked || m.lanes();
    })
    .catch((err) => {
        failed = true;
        postMessage({ type: "error", message: `the worker's wasm did not load: ${err?.message ?? err}` });
    });

// A yield that lets queued messages in between two runs (a zero-delay
// setTimeout is clamped to 4 ms once nested; a MessageChannel is not).
const tick = new MessageChannel();
tick.port1.onmessage = () => step();
const yieldThenStep = () => tick.port2.postMessage(0);

// Ask for more while half of the last chunk is still queued: the page answers
// between its frames, which in a slow browser are 100-300 ms apart, so asking
// only at the last run left the worker idle for most of a frame per chunk.
function askIfLow() {
    if (!needed && !noMore && queue.length <= Math.max(1, lastChunk >> 1)) {
        needed = true;
        postMessage({ type: "need", queued: queue.length });
    }
}

function step() {
    if (failed || runner === null || queue.length === 0) {
        pumping = false;
        return;
    }
    // One lockstep group (a lone run flies on its own: the same as run()).
    const group = queue.splice(0, Math.min(lanes, queue.length));
    askIfLow();
    const t0 = performance.now();
    let rows;
    try {
        rows = group.length === 1 ? [runner.run(group[0])] : runner.run_many(Uint32Array.from(group), lanes);
    } catch (err) {
        failed = true;
        pumping = false;
        const index = group[0];
        postMessage({ type: "error", index, message: `run ${group.join(", ")}: ${err?.message ?? err}` });
        return;
    }
    // The group's time, shared by its runs.
    const ms = (performance.now() - t0) / group.length;
    group.forEach((index, i) => postMessage({ type: "row", index, row: rows[i], ms }));
    yieldThenStep();
}

function pump() {
    if (!pumping && runner !== null && queue.length > 0) {
        pumping = true;
        yieldThenStep();
    }
}

onmessage = async (ev) => {
    const msg = ev.data ?? {};
    await loaded;
    if (failed) return;
    switch (msg.type) {
        case "spec":
            try {
                runner?.free();
                runner = new core.BatchRunner(msg.spec);
                postMessage({ type: "ready", runs: runner.len(), version: core.version(), simd128: core.simd128(), lanes });
            } catch (err) {
                failed = true;
                postMessage({ type: "error", message: `the batch spec was refused: ${err?.message ?? err}` });
            }
            pump();
            break;
        case "runs":
            needed = false;
            if (msg.indices.length === 0) noMore = true;
            else lastChunk = msg.indices.length;
            for (const k of msg.indices) queue.push(k);
            askIfLow();
            pump();
            break;
        case "optimise":
            try {
                const done = core.optimise(msg.problem, (text) => postMessage({ type: "eval", eval: text }));
                postMessage({ type: "optimised", done });
            } catch (err) {
                postMessage({ type: "error", message: `the optimiser failed: ${err?.message ?? err}` });
            }
            break;
        case "report":
            try {
                report?.free();
                report = new core.ReportBuild((fraction, what, runs) =>
                    postMessage({ type: "progress", fraction, what, runs }));
                postMessage({ type: "report-spec", spec: report.spec() });
            } catch (err) {
                postMessage({ type: "error", message: `the report failed: ${err?.message ?? err}` });
            }
            break;
        case "report-rows":
            try {
                if (report === null) throw new Error("no report is being built");
                const text = report.finish(msg.rows);
                report.free();
                report = null;
                postMessage({ type: "report", report: text });
            } catch (err) {
                postMessage({ type: "error", message: `the report failed: ${err?.message ?? err}` });
            }
            break;
        case "cancel":
            queue.length = 0;
            noMore = true;
            postMessage({ type: "cancelled" });
            break;
        default:
            postMessage({ type: "error", message: `unknown message type ${JSON.stringify(msg.type)}` });
    }
};
