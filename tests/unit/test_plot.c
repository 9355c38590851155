/* Plots (gd_plot_*): a sweep plot, a comparison and an xy plot are produced as PNG and SVG.
 * Checks: the PNG signature (ISO/IEC 15948 §5.2: 89 50 4E 47 0D 0A 1A 0A), a size > 10 kB
 * (a 1200 × 800 plot with curves, text and fills; an empty or failed page is ~3 kB); the PNG
 * read back whole by libpng (every chunk CRC and the zlib stream are checked on the way) as
 * 1200 × 800 8-bit RGB without alpha (docs/output.md, "Plots"), white in the corners (the
 * background) and with pixels of exactly the first series colour, tab10 blue (31, 119, 180),
 * which every plot here draws a curve in (a swapped red/blue channel order or a wrong
 * un-premultiplication would leave none); the SVG root element with the page size in pt and
 * the closing tag; no temporary files left; GD_EIO (not a crash) for an unwritable folder;
 * gd_plot_warm_up writes nothing and leaves the next plot byte for byte the same.
 * The data are synthetic: a linear single-degree-of-freedom amplification
 * 1 + 0.8 / sqrt((1 − r²)² + (2ζr)²) with r = n / n_res (closed form), and a down sweep
 * shifted to mimic hysteresis.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "geardyn/gd_report.h"

#include <dirent.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "test_support.h"
#include "test_tmpdir.h"

/** Minimum size of a real plot, bytes (see header comment). */
#define MIN_PLOT_BYTES 10000L
/** Page size of every plot, px (PNG) and pt (SVG): docs/output.md, "Plots". */
#define PLOT_W 1200u
#define PLOT_H 800u
/** Fewest pixels of exactly the first series colour: a curve ~3 px wide across the ~1000 px
 *  wide frame gives thousands (anti-aliased edges aside). */
#define MIN_SERIES_PIXELS 500u
#define NPTS 180u

/* The folder of gd_test_root_setup, kept (and named on stderr) if GD_KEEP_PLOTS is set. */
static int teardown(void **state) {
  if (getenv("GD_KEEP_PLOTS") != NULL) {
    fprintf(stderr, "plots kept in %s\n", gd_test_root());
    return 0;
  }
  return gd_test_root_teardown(state);
}

static long file_size(const char *path) {
  struct stat st;
  return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

/* The PNG decoded by libpng (simplified API: it reads every chunk and the whole image). */
static void check_png_pixels(const char *path) {
  png_image img;
  memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  assert_true(png_image_begin_read_from_file(&img, path));
  assert_int_equal(img.width, PLOT_W);
  assert_int_equal(img.height, PLOT_H);
  assert_true((img.format & PNG_FORMAT_FLAG_COLOR) != 0);
  assert_true((img.format & PNG_FORMAT_FLAG_ALPHA) == 0);
  img.format = PNG_FORMAT_RGB;
  size_t n = (size_t)PNG_IMAGE_SIZE(img);
  assert_int_equal(n, (size_t)PLOT_W * PLOT_H * 3);
  unsigned char *px = malloc(n);
  assert_non_null(px);
  assert_true(png_image_finish_read(&img, NULL, px, 0, NULL));
  static const unsigned char white[3] = {255, 255, 255}, blue[3] = {31, 119, 180};
  assert_memory_equal(px, white, 3);
  assert_memory_equal(px + n - 3, white, 3);
  size_t n_blue = 0;
  for (size_t i = 0; i < n; i += 3) {
    n_blue += memcmp(px + i, blue, 3) == 0;
  }
  assert_true(n_blue >= MIN_SERIES_PIXELS);
  free(px);
}

static void check_png_svg(const char *noext) {
  char p[1024];
  snprintf(p, sizeof p, "%s.png", noext);
  FILE *fp = fopen(p, "rb");
  assert_non_null(fp);
  unsigned char sig[8];
  assert_int_equal(fread(sig, 1, 8, fp), 8);
  fclose(fp);
  static const unsigned char png_sig[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  assert_memory_equal(sig, png_sig, 8);
  assert_true(file_size(p) > MIN_PLOT_BYTES);
  check_png_pixels(p);

  snprintf(p, sizeof p, "%s.svg", noext);
  long n = file_size(p);
  assert_true(n > 0);
  char *buf = malloc((size_t)n + 1);
  assert_non_null(buf);
  fp = fopen(p, "rb");
  assert_non_null(fp);
  assert_int_equal(fread(buf, 1, (size_t)n, fp), (size_t)n);
  fclose(fp);
  buf[n] = '\0';
  const char *root = strstr(buf, "<svg");
  assert_non_null(root);
  char size_attr[64];
  snprintf(size_attr, sizeof size_attr, "width=\"%upt\" height=\"%upt\"", PLOT_W, PLOT_H);
  assert_non_null(strstr(root, size_attr));
  assert_non_null(strstr(root, "</svg>"));
  free(buf);
}

/* No "*.tmp" left next to the results. */
static void check_no_tmp(void) {
  DIR *d = opendir(gd_test_root());
  assert_non_null(d);
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    size_t l = strlen(e->d_name);
    assert_false(l > 4 && strcmp(e->d_name + l - 4, ".tmp") == 0);
  }
  closedir(d);
}

static double sdof(double rpm, double res_rpm, double zeta) {
  double r = rpm / res_rpm;
  return 1.0 + 0.8 / sqrt((1.0 - r * r) * (1.0 - r * r) + (2.0 * zeta * r) * (2.0 * zeta * r));
}

/* A sweep result filled by hand (the struct is plain data). */
static void fill_sweep(gd_sweep_result *r, gd_point *up, gd_point *down, double res_rpm,
                       double shift) {
  memset(r, 0, sizeof *r);
  r->n = NPTS;
  r->up = up;
  r->down = down;
  for (unsigned i = 0; i < NPTS; ++i) {
    double rpm = 100.0 + (9000.0 - 100.0) * (double)i / (double)(NPTS - 1);
    gd_point *u = &up[i], *d = &down[i];
    memset(u, 0, sizeof *u);
    u->pinion_speed = rpm * GD_TEST_RPM;
    /* jump: the up sweep stays on the upper branch a little past the resonance */
    u->dynamic_factor = sdof(rpm - shift, res_rpm, 0.08) +
                        0.15 * exp(-pow((rpm - 0.5 * res_rpm) / 150.0, 2.0)) +
                        0.10 * exp(-pow((rpm - 1.5 * res_rpm) / 200.0, 2.0));
    u->contact_loss_fraction = u->dynamic_factor > 2.2 ? 0.2 : 0.0;
    *d = *u;
    d->dynamic_factor = sdof(rpm + shift, res_rpm, 0.08) +
                        0.15 * exp(-pow((rpm - 0.5 * res_rpm) / 150.0, 2.0));
    d->contact_loss_fraction = 0.0;
  }
  r->main_resonance_speed = res_rpm * GD_TEST_RPM;
  r->natural_frequency = res_rpm / 60.0 * 49.0;
}

static void test_plot_sweep(void **state) {
  (void)state;
  if (!gd_plot_available()) {
    skip();
  }
  static gd_point up[NPTS], down[NPTS];
  gd_sweep_result r;
  fill_sweep(&r, up, down, 3600.0, 150.0);
  char noext[700];
  snprintf(noext, sizeof noext, "%s/sweep", gd_test_root());
  gd_error err;
  gd_error_clear(&err);
  gd_sweep_summary *sum = NULL;
  assert_int_equal(gd_sweep_summarize(&r, &sum, &err), GD_OK);
  assert_int_equal(gd_plot_sweep(noext, "Paper pair (z = 49/51, m = 4 mm), T = 500 N·m", &r, sum,
                                 &err),
                   GD_OK);
  gd_sweep_summary_destroy(&sum);
  check_png_svg(noext);
  /* up only */
  r.down = NULL;
  snprintf(noext, sizeof noext, "%s/sweep_up", gd_test_root());
  assert_int_equal(gd_sweep_summarize(&r, &sum, &err), GD_OK);
  assert_int_equal(gd_plot_sweep(noext, "up only", &r, sum, &err), GD_OK);
  gd_sweep_summary_destroy(&sum);
  check_png_svg(noext);
  check_no_tmp();
}

static void test_plot_compare(void **state) {
  (void)state;
  if (!gd_plot_available()) {
    skip();
  }
  static gd_point up1[NPTS], down1[NPTS], up2[NPTS], down2[NPTS];
  gd_sweep_result r1, r2;
  fill_sweep(&r1, up1, down1, 3600.0, 150.0);
  fill_sweep(&r2, up2, down2, 4100.0, 60.0);
  for (unsigned i = 0; i < NPTS; ++i) {
    up2[i].dynamic_factor = 1.0 + 0.7 * (up2[i].dynamic_factor - 1.0);
    down2[i].dynamic_factor = 1.0 + 0.7 * (down2[i].dynamic_factor - 1.0);
  }
  const gd_sweep_result *rs[2] = {&r1, &r2};
  const char *labels[2] = {"standard (ε = 1.68)", "HCR (ε = 2.08)"};
  char noext[700];
  snprintf(noext, sizeof noext, "%s/compare", gd_test_root());
  gd_error err;
  assert_int_equal(gd_plot_sweep_compare(noext, "Standard against high contact ratio", rs,
                                         labels, 2, &err),
                   GD_OK);
  check_png_svg(noext);
  assert_int_equal(gd_plot_sweep_compare(noext, "none", rs, labels, 0, &err), GD_EINVAL);
}

static void test_plot_xy(void **state) {
  (void)state;
  if (!gd_plot_available()) {
    skip();
  }
  enum { N = 400 };
  double f[N], a[N], b[N];
  for (int i = 0; i < N; ++i) {
    f[i] = 25.0 * (double)i; /* Hz */
    /* mesh-frequency harmonics at 2941 Hz (49 teeth at 3600 rpm) over a noise floor */
    a[i] = 1e-4 + 0.5 * exp(-pow((f[i] - 2941.0) / 40.0, 2.0)) +
           0.05 * exp(-pow((f[i] - 5882.0) / 40.0, 2.0));
    b[i] = 0.3 * a[i];
  }
  const double *ys[2] = {a, b};
  const char *labels[2] = {"DTE", "TE"};
  gd_plot_lines spec = {"DTE spectrum at 3600 rpm", "frequency (Hz)", "amplitude (µm)", f, N,
                        ys, labels, 2, 1};
  char noext[700];
  snprintf(noext, sizeof noext, "%s/spectrum", gd_test_root());
  gd_error err;
  assert_int_equal(gd_plot_xy(noext, &spec, &err), GD_OK);
  check_png_svg(noext);
  spec.log_y = 0;
  spec.labels = NULL;
  snprintf(noext, sizeof noext, "%s/linear", gd_test_root());
  assert_int_equal(gd_plot_xy(noext, &spec, &err), GD_OK);
  check_png_svg(noext);
  spec.n = 1;
  assert_int_equal(gd_plot_xy(noext, &spec, &err), GD_EINVAL);
}

static void test_plot_unwritable(void **state) {
  (void)state;
  if (!gd_plot_available()) {
    skip();
  }
  double x[2] = {0.0, 1.0}, y[2] = {0.0, 1.0};
  const double *ys[1] = {y};
  gd_plot_lines spec = {"t", "x (-)", "y (-)", x, 2, ys, NULL, 1, 0};
  char noext[700];
  snprintf(noext, sizeof noext, "%s/no/such/folder/p", gd_test_root());
  gd_error err;
  gd_error_clear(&err);
  assert_int_equal(gd_plot_xy(noext, &spec, &err), GD_EIO);
  assert_non_null(strstr(err.message, "no/such/folder"));
}

/* Several threads plotting at once: the PLplot lock (report/plot_impl.h) must serialize them;
 * without it PLplot's shared stream table is corrupted. */
static void test_plot_parallel(void **state) {
  (void)state;
  if (!gd_plot_available()) {
    skip();
  }
  enum { N = 50, NPLOTS = 4 };
  double x[N], y[N];
  for (int i = 0; i < N; ++i) {
    x[i] = (double)i;
    y[i] = sin(0.2 * (double)i);
  }
  int status[NPLOTS];
#pragma omp parallel for num_threads(2)
  for (int k = 0; k < NPLOTS; ++k) {
    const double *ys[1] = {y};
    gd_plot_lines spec = {"parallel", "x (-)", "y (-)", x, N, ys, NULL, 1, 0};
    char noext[700];
    snprintf(noext, sizeof noext, "%s/par%d", gd_test_root(), k);
    gd_error e;
    status[k] = gd_plot_xy(noext, &spec, &e);
  }
  for (int k = 0; k < NPLOTS; ++k) {
    assert_int_equal(status[k], GD_OK);
    char noext[700];
    snprintf(noext, sizeof noext, "%s/par%d", gd_test_root(), k);
    char p[800];
    snprintf(p, sizeof p, "%s.png", noext);
    assert_true(file_size(p) > 0);
    /* the same page rendered alone or in parallel gives the same file (cairo output is
     * deterministic): a race would show as a different or truncated file */
    char p0[800];
    snprintf(p0, sizeof p0, "%s/par0.png", gd_test_root());
    assert_int_equal(file_size(p), file_size(p0));
  }
}

static size_t count_entries(void) {
  DIR *d = opendir(gd_test_root());
  assert_non_null(d);
  size_t n = 0;
  while (readdir(d) != NULL) {
    ++n;
  }
  closedir(d);
  return n;
}

static unsigned char *read_all(const char *path, long *n) {
  *n = file_size(path);
  assert_true(*n > 0);
  unsigned char *buf = malloc((size_t)*n);
  assert_non_null(buf);
  FILE *fp = fopen(path, "rb");
  assert_non_null(fp);
  assert_int_equal(fread(buf, 1, (size_t)*n, fp), (size_t)*n);
  fclose(fp);
  return buf;
}

/* gd_plot_warm_up writes nothing and changes no plot: the PNG encoder is deterministic, so
 * the same page plotted before and after a warm-up (here inside an OpenMP team, so possibly
 * on another thread, as in the CLI) is the same file byte for byte. */
static void test_plot_warm_up(void **state) {
  (void)state;
  if (!gd_plot_available()) {
    skip();
  }
  enum { N = 60 };
  double x[N], y[N];
  for (int i = 0; i < N; ++i) {
    x[i] = (double)i;
    y[i] = cos(0.1 * (double)i);
  }
  const double *ys[1] = {y};
  const char *labels[1] = {"K#dv#u"};
  gd_plot_lines spec = {"warm-up check", "x (-)", "y (-)", x, N, ys, labels, 1, 0};
  char a[700], b[700];
  snprintf(a, sizeof a, "%s/warm_a", gd_test_root());
  snprintf(b, sizeof b, "%s/warm_b", gd_test_root());
  gd_error err;
  assert_int_equal(gd_plot_xy(a, &spec, &err), GD_OK);
  size_t before = count_entries();
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    gd_plot_warm_up();
  }
  assert_int_equal(count_entries(), before);
  assert_int_equal(gd_plot_xy(b, &spec, &err), GD_OK);
  check_png_svg(b);
  char pa[800], pb[800];
  snprintf(pa, sizeof pa, "%s.png", a);
  snprintf(pb, sizeof pb, "%s.png", b);
  long na = 0, nb = 0;
  unsigned char *da = read_all(pa, &na), *db = read_all(pb, &nb);
  assert_int_equal(na, nb);
  assert_memory_equal(da, db, (size_t)na);
  free(da);
  free(db);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_plot_sweep),
      cmocka_unit_test(test_plot_compare),
      cmocka_unit_test(test_plot_xy),
      cmocka_unit_test(test_plot_unwritable),
      cmocka_unit_test(test_plot_parallel),
      cmocka_unit_test(test_plot_warm_up),
  };
  return cmocka_run_group_tests(tests, gd_test_root_setup, teardown);
}
