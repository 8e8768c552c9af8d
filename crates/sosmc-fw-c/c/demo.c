/* Drives the out-of-tree controller as its stack would: init, test, then the
 * 1 kHz loop with a state estimate and a setpoint, rotor forces out. At rest
 * below a setpoint 0.5 m up it must ask for more than hover thrust; a NaN in
 * the estimate must be reported and the forces held. Prints PASS or FAIL. */
#include <math.h>
#include <stdio.h>

#include "controller_sosmc.h"
#include "sosmc_fw.h"

int main(void)
{
    controllerOutOfTreeInit();
    if (!controllerOutOfTreeTest()) {
        printf("FAIL: init code %u (%s)\n", (unsigned)sosmcInitCode(), sosmcErrorField());
        return 1;
    }
    state_t st = {0};
    sensorData_t sens = {0};
    setpoint_t sp = {.position = {0.6f, 0.6f, 0.5f}, .yaw = 0.0f};
    control_t c = {0};
    int ok = 1;
    float sum = 0.0f;
    for (stabilizerStep_t tick = 0; tick < 20; tick++) {
        controllerOutOfTree(&c, &sp, &sens, &st, tick);
    }
    for (int i = 0; i < 4; i++) {
        printf("motor %d: %.4f\n", i + 1, (double)c.normalizedForces[i]);
        sum += c.normalizedForces[i];
        ok &= c.normalizedForces[i] >= 0.0f && c.normalizedForces[i] <= 1.0f;
    }
    /* Hover is m·g/b = Σω² → Σ normalised = m·g/(b·ω²max) = 0.216 with Table 3. */
    ok &= sum > 0.216f;
    float held[4];
    for (int i = 0; i < 4; i++) held[i] = c.normalizedForces[i];
    st.position.x = NAN;
    controllerOutOfTree(&c, &sp, &sens, &st, 20);
    ok &= (sosmcLastStatus() & SOSMC_FW_INPUT_NOT_FINITE) != 0;
    for (int i = 0; i < 4; i++) ok &= c.normalizedForces[i] == held[i];
    printf("after a NaN estimate: status %u, forces held\n", (unsigned)sosmcLastStatus());
    printf("%s\n", ok ? "PASS" : "FAIL");
    return ok ? 0 : 1;
}
