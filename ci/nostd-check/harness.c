/* Links the no_std staticlib (host build) into a C program, as a robot's firmware would, and
 * checks one thesis control tick: a clear front drives straight at the goal, an obstacle
 * ahead-left turns every wheel right. Built and run by `make nostd`. */
#include <math.h>
#include <stdio.h>

int thesis_control_tick(const double *ranges, double goal_distance_m, double goal_bearing_rad,
                        double dt_s, double *wheels);
float avoid_obstacle_steer(const float *ranges);
/* The host's precompiled `alloc` names the unwinding personality; panics abort here. */
void rust_eh_personality(void) {}

static int fail(const char *what) {
    fprintf(stderr, "nostd-check harness: %s\n", what);
    return 1;
}

int main(void) {
    double wheels[8];
    const double clear[6] = {10, 10, 10, 10, 10, 10};
    if (thesis_control_tick(clear, 5.0, 0.0, 0.01, wheels) != 0) return fail("clear tick failed");
    for (int i = 0; i < 4; i++) {
        if (fabs(wheels[i]) > 1e-12) return fail("clear front: a wheel is not straight");
        if (!(wheels[4 + i] > 0.0) || fabs(wheels[4 + i] - wheels[4]) > 1e-12)
            return fail("clear front: spins are not equal and forward");
    }
    const double ahead_left[6] = {10, 10, 1.0, 10, 10, 10};
    if (thesis_control_tick(ahead_left, 5.0, 0.2, 0.01, wheels) != 0)
        return fail("obstacle tick failed");
    for (int i = 0; i < 4; i++)
        if (!(wheels[i] < -0.3)) return fail("obstacle ahead-left: a wheel does not turn right");
    const float ranges[6] = {10, 10, 1, 10, 10, 10};
    if (!(avoid_obstacle_steer(ranges) < 0.0f)) return fail("table 3-1 does not turn right");
    printf("nostd-check: a thesis control tick runs without std (wheel 1 at %.3f rad, %.3f rad/s)\n",
           wheels[0], wheels[4]);
    return 0;
}
