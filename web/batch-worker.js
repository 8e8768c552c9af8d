// A web worker that runs batch rows of the SOSMC core (a module worker:
// `new Worker("./batch-worker.js", { type: "module" })`).
//
// It loads the core's small wasm (crates/sosmc-worker, built by scripts/web into
// worker/sosmc_worker.js + worker/sosmc_worker_bg.wasm beside this file), parses
// the batch spec once, and runs the indices it is given one at a time, yielding
// between two runs so that a cancel (or more work) is read at once.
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
//   { type: "ready", runs, version }        the wasm is loaded and the spec parsed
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

import init, { BatchRunner, ReportBuild, optimise, version } from "./worker/sosmc_worker.js";

let runner = null;
let failed = false;
const queue = [];
let asked = false;     // a "need" is outstanding
let noMore = false;    // the page said there is no more work
let lastChunk = 1;     // the size of the last chunk the page sent
let pumping = false;
let report = null;     // the report being built (a ReportBuild), between "report" and "report-rows"

// The handler is in place before the wasm loads (a message that arrives during
// `init()` waits on `loaded`, it is not lost).
const loaded = init().catch((err) => {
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
    if (!asked && !noMore && queue.length <= Math.max(1, lastChunk >> 1)) {
        asked = true;
        postMessage({ type: "need", queued: queue.length });
    }
}

function step() {
    if (failed || runner === null || queue.length === 0) {
        pumping = false;
        return;
    }
    const index = queue.shift();
    askIfLow();
    const t0 = performance.now();
    let row;
    try {
        row = runner.run(index);
    } catch (err) {
        failed = true;
        pumping = false;
        postMessage({ type: "error", index, message: `run ${index}: ${err?.message ?? err}` });
        return;
    }
    postMessage({ type: "row", index, row, ms: performance.now() - t0 });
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
                runner = new BatchRunner(msg.spec);
                postMessage({ type: "ready", runs: runner.len(), version: version() });
            } catch (err) {
                failed = true;
                postMessage({ type: "error", message: `the batch spec was refused: ${err?.message ?? err}` });
            }
            pump();
            break;
        case "runs":
            asked = false;
            if (msg.indices.length === 0) noMore = true;
            else lastChunk = msg.indices.length;
            for (const k of msg.indices) queue.push(k);
            askIfLow();
            pump();
            break;
        case "optimise":
            try {
                const done = optimise(msg.problem, (text) => postMessage({ type: "eval", eval: text }));
                postMessage({ type: "optimised", done });
            } catch (err) {
                postMessage({ type: "error", message: `the optimiser failed: ${err?.message ?? err}` });
            }
            break;
        case "report":
            try {
                report?.free();
                report = new ReportBuild((fraction, what, runs) =>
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
