/* geardyn CLI — plot set-up overlapped with the computation.
 * The first plot of a process loads PLplot's cairo driver, fontconfig's configuration, the
 * fonts and their glyphs (~25 ms, bench/README.md "Where geardyn's time goes"). A sweep
 * computes on one thread, so the computation moves to a second thread while the calling
 * thread does that set-up (gd_plot_warm_up). It is the calling thread that later draws the
 * plots, and pango keeps its fonts per thread: warming up anywhere else would leave part of
 * the work to be done again. The result files do not change.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <pthread.h>

#include "cli.h"

typedef struct {
  void (*fn)(void *);
  void *arg;
} job;

static void *job_main(void *p) {
  const job *j = p;
  j->fn(j->arg);
  return NULL;
}

void cli_run_warming_plots(void (*fn)(void *), void *arg) {
  job j = {fn, arg};
  pthread_t t;
  if (pthread_create(&t, NULL, job_main, &j) != 0) {
    fn(arg); /* no thread: the first plot does the set-up itself */
    return;
  }
  gd_plot_warm_up();
  pthread_join(t, NULL);
}
