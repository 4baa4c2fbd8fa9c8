/* consumer_c POLICY.h5: a C controller of the installed runtime (tests/install). The inputs of
 * tests/deploy/c_api_example_main.c (the build tree's cdds_c_example): 20 steps in a corridor
 * 1.6 m wide, the user pushing forward and turning a little; prints each command (v_ref
 * omega_ref, 9 digits), as cdds_c_example does. */
#include <math.h>
#include <stdio.h>

#include "cdds/deploy/cdds_policy.h"

#define BEAMS 360
#define STEPS 20

int main(int argc, char** argv) {
  float scan[BEAMS];
  char err[256];
  int i;
  cdds_policy* p;
  if (argc != 2) {
    fprintf(stderr, "usage: consumer_c POLICY.h5\n");
    return 2;
  }
  p = cdds_policy_load(argv[1], err, sizeof err);
  if (p == NULL) {
    fprintf(stderr, "consumer_c: %s\n", err);
    return 1;
  }
  if (cdds_policy_lidar_beams(p) != BEAMS) {
    fprintf(stderr, "consumer_c: %s takes %d beams\n", argv[1], cdds_policy_lidar_beams(p));
    cdds_policy_free(p);
    return 1;
  }
  for (i = 0; i < BEAMS; ++i) {
    const double a = -M_PI / 2 + M_PI * (i + 0.5) / BEAMS;
    const double s = fabs(sin(a));
    scan[i] = (float)(s > 0.8 / 6.0 ? 0.8 / s : 6.0);
  }
  for (i = 0; i < STEPS; ++i) {
    float v, w;
    if (cdds_policy_act(p, scan, BEAMS, 0.8f, 0.1f * (float)(i % 5 - 2), 0.03f * (float)i, 0.0f,
                        &v, &w) != 0) {
      fprintf(stderr, "consumer_c: cdds_policy_act failed at step %d\n", i);
      cdds_policy_free(p);
      return 1;
    }
    printf("%.9g %.9g\n", v, w);
  }
  cdds_policy_free(p);
  return 0;
}
