// The CPU seconds of a batch's web workers, from /proc (Linux): shared by the
// workers' test and the side-by-side page benchmark.

import { readFileSync, readdirSync } from "node:fs";

/** utime + stime of a /proc stat line, in seconds, and the parent pid. */
function procStat(file) {
    const stat = readFileSync(file, "utf8");
    // Fields after the command's closing parenthesis: state ppid ... utime(14) stime(15).
    const f = stat.slice(stat.lastIndexOf(")") + 2).split(" ");
    return { ppid: Number(f[1]), cpu: (Number(f[11]) + Number(f[12])) / 100 };
}

/**
 * A snapshot of this browser's renderer processes' CPU seconds (user + system),
 * from /proc (Linux; null elsewhere): each process's total (which keeps the time
 * of threads that have ended) and each of its live threads'. The dedicated
 * workers run as threads of their page's renderer and end with the batch, so
 * `workersCpuS(before, after)` is the renderers' CPU time over the batch less
 * that of the threads alive at both ends (the page's own thread, the thread
 * pool that compiles wasm): the workers' CPU time, which a machine shared with
 * other work does not stretch the way it stretches wall time.
 */
export function rendererCpu() {
    try {
        const procs = [];
        for (const d of readdirSync("/proc")) {
            if (!/^\d+$/.test(d)) continue;
            try {
                procs.push({ pid: Number(d), ...procStat(`/proc/${d}/stat`), cmd: readFileSync(`/proc/${d}/cmdline`, "utf8") });
            } catch {
                // a process that ended meanwhile
            }
        }
        const mine = new Set([process.pid]);
        for (let grew = true; grew;) {
            grew = false;
            for (const p of procs) if (!mine.has(p.pid) && mine.has(p.ppid)) { mine.add(p.pid); grew = true; }
        }
        const snap = { total: 0, threads: new Map() };
        for (const p of procs.filter((p) => mine.has(p.pid) && p.cmd.includes("--type=renderer"))) {
            snap.total += p.cpu;
            for (const t of readdirSync(`/proc/${p.pid}/task`)) {
                try {
                    snap.threads.set(`${p.pid}/${t}`, procStat(`/proc/${p.pid}/task/${t}/stat`).cpu);
                } catch {
                    // a thread that ended meanwhile
                }
            }
        }
        return snap;
    } catch {
        return null;
    }
}

export function workersCpuS(before, after) {
    if (!before || !after) return null;
    let kept = 0;
    for (const [t, cpu] of after.threads) if (before.threads.has(t)) kept += cpu - before.threads.get(t);
    return after.total - before.total - kept;
}
