/* The smallest firmware that links the law: init once, step in a loop. Its
 * size (arm-none-eabi-size) is the flash and RAM the controller costs, with a
 * vector table and no C library; linked with --gc-sections, it is also the
 * no-panic check (the Rust panic handler calls a symbol defined nowhere). */
#include "sosmc_fw.h"
#include "design.h"

static SosmcFwController ctl;
static SosmcFwInput in;
static volatile SosmcFwOutput out;
extern unsigned __stack_top;

void Reset_Handler(void);
__attribute__((section(".vectors"), used)) static void (*const vectors[2])(void) = {
    (void (*)(void))&__stack_top, Reset_Handler,
};

void Reset_Handler(void)
{
    volatile unsigned *cpacr = (volatile unsigned *)0xE000ED88u;
    *cpacr |= 0xFu << 20;
    __asm__ volatile("dsb\n isb");
    sosmc_fw_init(&ctl, &SOSMC_DESIGN);
    for (;;) {
        SosmcFwOutput o;
        sosmc_fw_step(&ctl, &in, &o);
        out = o;
    }
}
