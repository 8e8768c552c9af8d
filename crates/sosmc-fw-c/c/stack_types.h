/* Minimal stand-ins for the types an open flight stack hands an out-of-tree
 * controller, so that controller_sosmc.c compiles here. They are this
 * project's own definitions, shaped after the Crazyflie firmware's
 * out-of-tree controller interface (its entry points controllerOutOfTreeInit,
 * controllerOutOfTreeTest and controllerOutOfTree, a 1 kHz stabilizer loop,
 * per-motor force commands); the field names and units below are
 * assumptions, not that stack's headers (see the README, "Firmware"). */
#ifndef SOSMC_STACK_TYPES_H
#define SOSMC_STACK_TYPES_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    float x, y, z;
} vec3_t;

/* Euler angles in degrees (as flight stacks usually log them). */
typedef struct {
    float roll, pitch, yaw;
} attitude_t;

/* The state estimate: world-frame position (m) and velocity (m/s), attitude (deg). */
typedef struct {
    vec3_t position;
    vec3_t velocity;
    attitude_t attitude;
} state_t;

/* Body rates from the gyro, deg/s. */
typedef struct {
    vec3_t gyro;
} sensorData_t;

/* A full-state setpoint: position, velocity, acceleration (world frame), yaw (deg) and its rate (deg/s). */
typedef struct {
    vec3_t position;
    vec3_t velocity;
    vec3_t acceleration;
    float yaw;
    float yaw_rate;
} setpoint_t;

typedef enum {
    controlModeForce = 1, /* normalizedForces[] per motor, 0..1 */
} control_mode_t;

typedef struct {
    control_mode_t controlMode;
    float normalizedForces[4];
} control_t;

/* The stabilizer loop's tick counter. */
typedef uint32_t stabilizerStep_t;

#define RATE_MAIN_LOOP 1000
/* True on the ticks of a RATE_HZ task inside the RATE_MAIN_LOOP loop. */
#define RATE_DO_EXECUTE(RATE_HZ, TICK) (((TICK) % (RATE_MAIN_LOOP / (RATE_HZ))) == 0)

#endif
