/* Bare-metal start for the emulated Cortex-M4F (QEMU's mps2-an386): the
 * vector table, then the FPU on (CPACR: CP10 and CP11 full access), .bss
 * zeroed, semihosting's stdio opened (newlib's librdimon), main, exit. The
 * ELF is loaded into RAM as linked (mps2_an386.ld), so nothing is copied. */
#include <stdlib.h>

extern int main(int argc, char **argv);
extern void initialise_monitor_handles(void);
extern unsigned __bss_start__, __bss_end__, __stack_top;

void Reset_Handler(void);

static void fault(void)
{
    exit(99);
}

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))&__stack_top, Reset_Handler, fault, fault, fault, fault, fault, 0, 0, 0, 0,
    fault, fault, 0, fault, fault,
};

void Reset_Handler(void)
{
    volatile unsigned *cpacr = (volatile unsigned *)0xE000ED88u;
    *cpacr |= 0xFu << 20;
    __asm__ volatile("dsb\n isb");
    for (unsigned *p = &__bss_start__; p < &__bss_end__; p++) *p = 0;
    initialise_monitor_handles();
    exit(main(0, 0));
}
