/* The out-of-tree controller's entry points (see controller_sosmc.c). */
#ifndef SOSMC_CONTROLLER_H
#define SOSMC_CONTROLLER_H

#include "stack_types.h"

void controllerOutOfTreeInit(void);
bool controllerOutOfTreeTest(void);
void controllerOutOfTree(control_t *control, const setpoint_t *setpoint,
                         const sensorData_t *sensors, const state_t *state,
                         const stabilizerStep_t tick);
/* Diagnostics of this example. */
uint32_t sosmcInitCode(void);
const char *sosmcErrorField(void);
uint32_t sosmcLastStatus(void);

#endif
