/* sosmc export: scenario `paper`, design from the paper's scenario (the default), dt 0.002 s.
 * The design of a sosmc-fw controller (include after sosmc_fw.h). */
#ifndef SOSMC_DESIGN_H
#define SOSMC_DESIGN_H

#include "sosmc_fw.h"

#define SOSMC_DESIGN_SCENARIO "paper"
#define SOSMC_DESIGN_FORCED 0

static const SosmcFwConfig SOSMC_DESIGN = {
    .law = SOSMC_FW_LAW_SOSMC,
    .model = { .m = 1.1f, .l = 0.21f, .jx = 1.22f, .jy = 1.22f, .jz = 2.2f,
        .drag = { 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f }, .g = 9.81f, .b = 5.0f, .k = 2.0f, .omega_r_jr = 0.0f },
    .sosmc = { .cz = 1.0f, .cpsi = 1.0f, .eps = { 0.8f, 0.8f, 0.5f, 0.5f }, .n = { 2.0f, 2.0f, 5.0f, 5.0f },
        .boundary_layer = 0.05f,
        .x_theta = { 6.0f, 12.0f, 8.0f }, /* p2, p1, p0 */
        .y_phi = { 6.0f, 12.0f, 8.0f },
        .drag_aware = 0, .yaw_frame = 0, .schedule = SOSMC_FW_SCHEDULE_GUARDED },
    .pid = { .kp_xy = 1.5f, .ki_xy = 0.3f, .kd_xy = 1.6f, .kp_z = 4.0f, .ki_z = 1.0f,
        .kd_z = 3.0f, .kp_att = 64.0f, .kd_att = 14.4f, .kp_yaw = 4.0f, .kd_yaw = 4.0f,
        .max_tilt = 0.35f, .i_limit = 1.5f, .i_band = 0.05f },
    .saturate = 0,
    .omega_sq_max = 10.0f,
    .dt = 0.002f,
};

#endif
