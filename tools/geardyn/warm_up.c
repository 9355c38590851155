/* geardyn CLI — plot set-up on a second thread while a computation runs on one core.
 * The first plot of a process loads PLplot's cairo driver, fontconfig's configuration and
 * the fonts (~25 ms, bench/README.md "Where geardyn's time goes"); a sweep computes on one
 * thread, so on a second core that time is hidden instead of added after the computation.
 * The result files do not change: the warm-up draws a page that is not written.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <pthread.h>

#include "cli.h"

static void *warm_up_main(void *arg) {
  (void)arg;
  gd_plot_warm_up();
  return NULL;
}

void cli_warm_up_start(cli_warm_up *w) {
  /* without a thread the first plot simply does the set-up itself */
  w->started = pthread_create(&w->thread, NULL, warm_up_main, NULL) == 0;
}

void cli_warm_up_join(cli_warm_up *w) {
  if (w->started) {
    pthread_join(w->thread, NULL);
    w->started = 0;
  }
}
