/* Checks a sosmc-fw test-vector file (written by the f64 core: `sosmc export
 * --vectors FILE`) against the firmware law in f32 through its C ABI, with
 * the design of design.h. The same source runs on the host and on the
 * emulated Cortex-M4F (file I/O by semihosting). A file whose column names or
 * rows do not match is refused naming the line. Prints PASS or FAIL.
 *
 * Tolerance (crates/sosmc-export/src/tolerance.rs, derived there):
 *   |u_i - u_i(file)| <= F_i * 2^-24 * (1 + |u_i(file)|), F = 512, 8192, 8192, 512;
 *   ω²: (tol1/b + 2·max(tol2, tol3)/b + tol4/k)/4 + 16·2^-24.
 *
 * With SOSMC_COUNT_INSNS (the MCU build run under `qemu -icount shift=0`)
 * it also measures the instructions one control step takes (see count_insns). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sosmc_fw.h"
#include "design.h"

#define NCOL 33
static const char *COLUMNS =
    "t phi dphi theta dtheta psi dpsi x dx y dy z dz xd yd zd psid vxd vyd vzd dpsid "
    "axd ayd azd ddpsid u1 u2 u3 u4 w1 w2 w3 w4";
static const double FACTOR[4] = {512.0, 8192.0, 8192.0, 512.0};
static const double EPS = 5.9604644775390625e-08; /* 2^-24 */

static double tol_u(int i, double u) { return FACTOR[i] * EPS * (1.0 + fabs(u)); }

#define MAX_KEEP 64
static SosmcFwInput kept[MAX_KEEP]; /* rows kept for the instruction count */
static int n_kept;

#ifdef SOSMC_COUNT_INSNS
/* The MPS2 board's CMSDK timer 0 (a 32-bit down counter on the system clock).
 * Under `-icount shift=0` QEMU's virtual clock advances 1 ns per instruction,
 * so timer ticks measure instructions; the ticks per instruction are
 * calibrated on a loop of known length, not assumed. */
#define TIMER0_CTRL (*(volatile unsigned *)0x40000000u)
#define TIMER0_VALUE (*(volatile unsigned *)0x40000004u)
#define TIMER0_RELOAD (*(volatile unsigned *)0x40000008u)

static unsigned now(void) { return TIMER0_VALUE; }

/* 2 instructions an iteration (subs, bne), n iterations. */
static void known_loop(unsigned n)
{
    __asm__ volatile("1: subs %0, %0, #1\n bne 1b\n" : "+r"(n) : : "cc");
}

/* The stack one step uses: the 8 KB below the caller's stack pointer painted,
 * a step, then the deepest byte overwritten. */
__attribute__((noinline)) static unsigned stack_used(SosmcFwController *ctl, const SosmcFwInput *in)
{
    unsigned char *sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    volatile unsigned char *lo = sp - 8192, *p;
    for (p = lo; p < sp - 8; p++) *p = 0xA5;
    SosmcFwOutput out;
    sosmc_fw_step(ctl, in, &out);
    for (p = lo; p < sp - 8 && *p == 0xA5; p++) {
    }
    return (unsigned)(sp - (unsigned char *)p);
}

static void count_insns(SosmcFwController *ctl)
{
    TIMER0_RELOAD = 0xffffffffu;
    TIMER0_VALUE = 0xffffffffu;
    TIMER0_CTRL = 1u;
    const unsigned calib_iters = 1000000u;
    unsigned t0 = now();
    known_loop(calib_iters);
    unsigned calib_ticks = t0 - now();
    double insn_per_tick = 2.0 * calib_iters / (double)calib_ticks;
    const int steps = 5000;
    SosmcFwOutput out;
    volatile float sink = 0.0f;
    /* The loop alone (copying the input, reading the output) ... */
    t0 = now();
    for (int k = 0; k < steps; k++) {
        SosmcFwInput in = kept[k % n_kept];
        out.u[0] = in.state[0];
        sink += out.u[0];
    }
    unsigned base = t0 - now();
    /* ... and with the step. */
    t0 = now();
    for (int k = 0; k < steps; k++) {
        SosmcFwInput in = kept[k % n_kept];
        sosmc_fw_step(ctl, &in, &out);
        sink += out.u[0];
    }
    unsigned with = t0 - now();
    double per_step = ((double)with - (double)base) * insn_per_tick / steps;
    printf("calibration: %u timer ticks for %u instructions (%.2f instructions a tick)\n",
           calib_ticks, 2u * calib_iters, insn_per_tick);
    printf("instructions per control step: %.0f (mean of %d steps over %d vectors)\n", per_step,
           steps, n_kept);
    printf("stack of one step: at most %u bytes below the caller's frame\n", stack_used(ctl, &kept[1]));
    printf("share of a 168 MHz core at one instruction a cycle: 500 Hz %.3f %%, 1 kHz %.3f %%\n",
           per_step * 500.0 / 168e6 * 100.0, per_step * 1000.0 / 168e6 * 100.0);
}
#endif

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "vectors.txt";
    FILE *f = fopen(path, "r");
    if (!f) {
        printf("FAIL: cannot open %s\n", path);
        return 2;
    }
    static SosmcFwController ctl;
    if (sosmc_fw_init(&ctl, &SOSMC_DESIGN) != 0) {
        printf("FAIL: the design is refused: %s\n", sosmc_fw_error_field(&ctl));
        return 2;
    }
    static char line[4096];
    int lineno = 0, header = 0, format = 0, rows = 0, failed = 0;
    double worst[5] = {0};
    const double b = SOSMC_DESIGN.model.b, k = SOSMC_DESIGN.model.k;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        size_t len = strlen(line);
        while (len && (line[len - 1] == '\n' || line[len - 1] == '\r' || line[len - 1] == ' ')) line[--len] = 0;
        if (len == 0) continue;
        if (line[0] == '#') {
            if (strstr(line, "# format: sosmc-fw-vectors/1")) format = 1;
            continue;
        }
        if (!header) {
            if (!format || strcmp(line, COLUMNS) != 0) {
                printf("FAIL: line %d: not the column names of format sosmc-fw-vectors/1\n", lineno);
                return 2;
            }
            header = 1;
            continue;
        }
        float in_f[25];
        double out_d[8];
        char *p = line, *end;
        int n = 0;
        for (; n < NCOL; n++) {
            while (*p == ' ') p++;
            if (!*p) break;
            if (n < 25) in_f[n] = strtof(p, &end);
            else out_d[n - 25] = strtod(p, &end);
            if (end == p || (*end != ' ' && *end != 0)) {
                printf("FAIL: line %d, column %d: not a number\n", lineno, n + 1);
                return 2;
            }
            p = end;
        }
        while (*p == ' ') p++;
        if (n != NCOL || *p) {
            printf("FAIL: line %d: %s numbers, the header has %d columns\n", lineno,
                   n != NCOL ? "too few" : "too many", NCOL);
            return 2;
        }
        SosmcFwInput in;
        memcpy(in.state, &in_f[1], sizeof in.state);
        memcpy(in.pos, &in_f[13], sizeof in.pos);
        memcpy(in.vel, &in_f[17], sizeof in.vel);
        memcpy(in.acc, &in_f[21], sizeof in.acc);
        if (n_kept < MAX_KEEP) kept[n_kept++] = in;
        SosmcFwOutput out;
        sosmc_fw_reset(&ctl);
        uint32_t st = sosmc_fw_step(&ctl, &in, &out);
        int bad = (st & (SOSMC_FW_INPUT_NOT_FINITE | SOSMC_FW_OUTPUT_NOT_FINITE | SOSMC_FW_NOT_READY)) != 0;
        double tw = 16.0 * EPS;
        for (int i = 0; i < 4; i++) {
            double d = fabs((double)out.u[i] - out_d[i]);
            double t = tol_u(i, out_d[i]);
            if (d / t > worst[i]) worst[i] = d / t;
            bad |= !(d <= t);
        }
        tw += (tol_u(0, out_d[0]) / b + 2.0 * fmax(tol_u(1, out_d[1]), tol_u(2, out_d[2])) / b +
               tol_u(3, out_d[3]) / k) / 4.0;
        for (int i = 0; i < 4; i++) {
            double d = fabs((double)out.omega_sq[i] - out_d[4 + i]);
            if (d / tw > worst[4]) worst[4] = d / tw;
            bad |= !(d <= tw);
        }
        if (bad && failed < 5) printf("line %d: outside the tolerance (u1 %.7g against %.7g)\n", lineno, (double)out.u[0], out_d[0]);
        failed += bad;
        rows++;
    }
    fclose(f);
    printf("vectors: %d rows of %s, %d outside the tolerance; worst |d|/tol u1..u4 %.4f %.4f %.4f %.4f, w %.4f\n",
           rows, path, failed, worst[0], worst[1], worst[2], worst[3], worst[4]);
    int ok = rows > 0 && failed == 0;
#ifdef SOSMC_COUNT_INSNS
    if (ok) count_insns(&ctl);
#endif
    printf("%s\n", ok ? "PASS" : "FAIL");
    return ok ? 0 : 1;
}
