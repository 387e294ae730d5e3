/* test_paper.c - the seed paper's reported figures, reproduced by the shipped models. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <math.h>

/* Figure 13: under the paper's assumptions (volumetric efficiency 1, no external leakage,
 * lossless accumulators) the rod side stays within ~0.93-1.0 MPa and line A within
 * ~0.18-0.38 MPa over the lift and lower cycle with 150 kg. */
static void test_figure13(void **state) {
  (void)state;
  const char *sets[] = {"p1.volumetric_efficiency=1", "p2.volumetric_efficiency=1", NULL};
  const char *cols[] = {"line_b.p_Pa", "line_a.p_Pa", NULL};
  tu_run r;
  tu_simulate(&r, "prototype2", sets, NULL, cols);
  double bmin = tu_min(&r, 0, 0, 14), bmax = tu_max(&r, 0, 0, 14);
  double amin = tu_min(&r, 1, 0, 14), amax = tu_max(&r, 1, 0, 14);
  print_message("line B %.3f..%.3f MPa (paper 0.93..1.0), line A %.3f..%.3f MPa (paper "
                "0.18..0.38)\n",
                bmin * 1e-6, bmax * 1e-6, amin * 1e-6, amax * 1e-6);
  assert_between(bmin, 0.90e6, 0.95e6);
  assert_between(bmax, 0.95e6, 1.02e6);
  assert_between(amin, 0.17e6, 0.25e6);
  assert_between(amax, 0.37e6, 0.40e6);
  tu_free(&r);
}

/* Figure 12: without accumulator B the rod side climbs to a few MPa (2.7 MPa in the paper);
 * with A + B it stays in a narrow band. */
static void test_figure12(void **state) {
  (void)state;
  const char *cols[] = {"line_b.p_Pa", NULL};
  tu_run a, ab;
  tu_simulate(&a, "prototype2-acc-a-only", NULL, NULL, cols);
  tu_simulate(&ab, "prototype2", NULL, NULL, cols);
  double peak_a = tu_max(&a, 0, 0, 7), lo = tu_min(&ab, 0, 0, 14), hi = tu_max(&ab, 0, 0, 14);
  print_message("A only: rod side peaks at %.2f MPa (paper 2.7); A+B: %.3f..%.3f MPa\n",
                peak_a * 1e-6, lo * 1e-6, hi * 1e-6);
  assert_between(peak_a, 1.8e6, 4e6);
  assert_true(hi - lo < 0.15e6);
  assert_true(peak_a > 2 * hi);
  tu_free(&a);
  tu_free(&ab);
}

/* Figure 5: prototype 1 at 400 rpm with 150 kg on the crane. */
static void test_figure5(void **state) {
  (void)state;
  const char *cols[] = {"line_p1.p_Pa", "line_p2.p_Pa", "motor.torque_Nm", NULL};
  tu_run r;
  tu_simulate(&r, "prototype1", NULL, NULL, cols);
  double p1_start = tu_mean(&r, 0, 1.4, 1.8), p1_end = tu_max(&r, 0, 1.2, 7);
  /* the lift runs at 400 rpm from 1.2 s to 6.8 s; P2's 2.42 MPa at 6.87 s is a spike as it
   * stops, not the lift's pressure (12.9: docs/models.md quoted it) */
  double p2_start = tu_min(&r, 1, 1.2, 2.0), p2_end = tu_max(&r, 1, 1.2, 6.8);
  double p2_spike = tu_max(&r, 1, 6.8, 7.2);
  double t_lift = tu_mean(&r, 2, 1.5, 6.5), t_lower = tu_mean(&r, 2, 7.7, 12);
  print_message("P1 line %.2f -> %.2f MPa (paper ~2 -> 4), P2 line %.2f -> %.2f MPa (paper ~0.1 "
                "-> 2.6; %.2f MPa as the lift stops), torque lifting %.1f Nm (paper 7), lowering "
                "%.1f Nm (paper 1)\n",
                p1_start * 1e-6, p1_end * 1e-6, p2_start * 1e-6, p2_end * 1e-6, p2_spike * 1e-6,
                t_lift, t_lower);
  /* the figures docs/models.md quotes */
  assert_near(p2_end, 2.20e6, 0.01e6);
  assert_near(p2_spike, 2.42e6, 0.01e6);
  assert_between(p1_start, 1.7e6, 2.4e6);
  assert_between(p1_end, 3.4e6, 4.6e6);
  assert_between(p2_start, 0.0, 0.3e6);
  assert_between(p2_end, 2.0e6, 3.0e6);
  assert_between(t_lift, 6.0, 11.0);
  assert_true(fabs(t_lower) < fabs(t_lift));
  tu_free(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_figure13),
      cmocka_unit_test(test_figure12),
      cmocka_unit_test(test_figure5),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
