/* Plots without the cairo driver: PLplot is pointed at a drivers folder that does not exist
 * (PLPLOT_DRV_DIR, read once when PLplot first lists its drivers, hence this separate test
 * process). Then gd_plot_available() must be false and the plot functions must fail with
 * GD_EIO and the message of gd_report.h's contract — not prompt for a device on stdin and
 * exit, which is what plinit() does without a usable device (shared/notes/debian-deps.md) —
 * and leave no file behind; gd_plot_warm_up() must return quietly. PLplot itself prints one
 * line about the missing folder.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "geardyn/gd_report.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static void test_no_cairo(void **state) {
  (void)state;
  assert_false(gd_plot_available());
  gd_plot_warm_up(); /* nothing to set up: returns without prompting for a device */
  char noext[600];
  const char *tmp = getenv("TMPDIR");
  snprintf(noext, sizeof noext, "%s/gd_nodriver_%ld", tmp != NULL ? tmp : "/tmp",
           (long)getpid());
  double x[2] = {0.0, 1.0}, y[2] = {1.0, 2.0};
  const double *ys[1] = {y};
  gd_plot_lines spec = {"t", "x (-)", "y (-)", x, 2, ys, NULL, 1, 0};
  gd_error err;
  gd_error_clear(&err);
  assert_int_equal(gd_plot_xy(noext, &spec, &err), GD_EIO);
  assert_non_null(strstr(err.message, "PLplot cairo driver not found: install plplot-driver-cairo"));
  char p[700];
  struct stat st;
  snprintf(p, sizeof p, "%s.png", noext);
  assert_int_not_equal(stat(p, &st), 0);
  gd_point pt;
  memset(&pt, 0, sizeof pt);
  pt.pinion_speed = 100.0;
  pt.dynamic_factor = 1.0;
  gd_sweep_result r;
  memset(&r, 0, sizeof r);
  r.n = 1;
  r.up = &pt;
  gd_error_clear(&err);
  gd_sweep_summary *sum = NULL;
  assert_int_equal(gd_sweep_summarize(&r, &sum, &err), GD_OK);
  assert_int_equal(gd_plot_sweep(noext, "t", &r, sum, &err), GD_EIO);
  gd_sweep_summary_destroy(&sum);
  assert_non_null(strstr(err.message, "plplot-driver-cairo"));
}

int main(void) {
  /* before any PLplot call */
  if (setenv("PLPLOT_DRV_DIR", "/nonexistent/geardyn-test-no-drivers", 1) != 0) {
    return 1;
  }
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_no_cairo)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
