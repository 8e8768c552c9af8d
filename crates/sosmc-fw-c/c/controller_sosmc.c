/* An out-of-tree controller for a flight stack of the kind stack_types.h
 * stands in for: the sosmc-fw law (f32, through sosmc_fw.h) run at
 * SOSMC_RATE_HZ inside the stack's 1 kHz loop, its design from
 * `sosmc export --format c` (design.h).
 *
 * The adapter's own work: degrees to radians; body rates (p, q, r) to the
 * Euler rates the law's state holds,
 *     φ̇ = p + (q sφ + r cφ) tan θ,  θ̇ = q cφ − r sφ,  ψ̇ = (q sφ + r cφ)/cos θ
 * (the Z-Y-X kinematics, derived from ω_body = E(φ, θ)·[φ̇ θ̇ ψ̇]ᵀ); rotor ω²
 * to the stack's normalised per-motor force (ω²/ω²max). Between the law's
 * ticks the last command is held. */
#include <math.h>

#include "sosmc_fw.h"
#include "design.h"
#include "stack_types.h"
#include "controller_sosmc.h"

#ifndef SOSMC_RATE_HZ
#define SOSMC_RATE_HZ 500
#endif

static SosmcFwController ctl; /* zeroed storage: nothing allocates */
static SosmcFwOutput last;
static uint32_t init_code = 1;

static const float DEG = 0.017453292519943295f;

void controllerOutOfTreeInit(void)
{
    init_code = sosmc_fw_init(&ctl, &SOSMC_DESIGN);
}

bool controllerOutOfTreeTest(void)
{
    /* The design's control period must be this task's. */
    float period_ratio = SOSMC_DESIGN.dt * (float)SOSMC_RATE_HZ;
    return init_code == 0 && fabsf(period_ratio - 1.0f) < 1e-3f;
}

uint32_t sosmcInitCode(void) { return init_code; }
const char *sosmcErrorField(void) { return sosmc_fw_error_field(&ctl); }
uint32_t sosmcLastStatus(void) { return last.status; }

void controllerOutOfTree(control_t *control, const setpoint_t *setpoint,
                         const sensorData_t *sensors, const state_t *state,
                         const stabilizerStep_t tick)
{
    control->controlMode = controlModeForce;
    if (RATE_DO_EXECUTE(SOSMC_RATE_HZ, tick)) {
        float phi = state->attitude.roll * DEG;
        float theta = state->attitude.pitch * DEG;
        float psi = state->attitude.yaw * DEG;
        float p = sensors->gyro.x * DEG, q = sensors->gyro.y * DEG, r = sensors->gyro.z * DEG;
        float sphi = sinf(phi), cphi = cosf(phi), ctheta = cosf(theta);
        float qr = q * sphi + r * cphi;
        SosmcFwInput in = {
            .state = {phi, p + qr * tanf(theta), theta, q * cphi - r * sphi, psi, qr / ctheta,
                      state->position.x, state->velocity.x, state->position.y, state->velocity.y,
                      state->position.z, state->velocity.z},
            .pos = {setpoint->position.x, setpoint->position.y, setpoint->position.z, setpoint->yaw * DEG},
            .vel = {setpoint->velocity.x, setpoint->velocity.y, setpoint->velocity.z, setpoint->yaw_rate * DEG},
            .acc = {setpoint->acceleration.x, setpoint->acceleration.y, setpoint->acceleration.z, 0.0f},
        };
        /* A non-finite estimate comes back as SOSMC_FW_INPUT_NOT_FINITE with the last safe output. */
        sosmc_fw_step(&ctl, &in, &last);
    }
    for (int i = 0; i < 4; i++) {
        control->normalizedForces[i] = last.rotor[i] / SOSMC_DESIGN.omega_sq_max;
    }
}
