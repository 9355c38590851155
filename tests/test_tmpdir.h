/* Files for tests: a private temporary folder (mkdtemp under $TMPDIR or /tmp, removed with
 * everything in it at the end), one such folder per test binary as cmocka group fixtures,
 * and reading a whole file back. SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef GD_TEST_TMPDIR_H
#define GD_TEST_TMPDIR_H

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

/* Creates $TMPDIR/<prefix>XXXXXX into buf; returns 0 on success, -1 otherwise. */
static inline int gd_test_tmpdir_make(char *buf, size_t size, const char *prefix) {
  const char *tmp = getenv("TMPDIR");
  const int n = snprintf(buf, size, "%s/%sXXXXXX", tmp != NULL ? tmp : "/tmp", prefix);
  if (n < 0 || (size_t)n >= size) {
    return -1;
  }
  return mkdtemp(buf) != NULL ? 0 : -1;
}

/* Removes dir and everything in it; returns 0 on success, -1 otherwise. */
static inline int gd_test_tmpdir_remove(const char *dir) {
  char cmd[1200];
  const int n = snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (n < 0 || (size_t)n >= sizeof cmd) {
    return -1;
  }
  return system(cmd) == 0 ? 0 : -1;
}

/* The binary's folder, made by gd_test_root_setup and removed by gd_test_root_teardown
 * (pass both to cmocka_run_group_tests). One buffer per test binary (static inline). */
#define GD_TEST_ROOT_SIZE 512
static inline char *gd_test_root(void) {
  static char root[GD_TEST_ROOT_SIZE];
  return root;
}

static inline int gd_test_root_setup(void **state) {
  (void)state;
  return gd_test_tmpdir_make(gd_test_root(), GD_TEST_ROOT_SIZE, "gd_test_");
}

static inline int gd_test_root_teardown(void **state) {
  (void)state;
  return gd_test_tmpdir_remove(gd_test_root());
}

/* The whole file as a NUL-terminated string (caller frees); NULL unless read completely. */
static inline char *gd_test_slurp(const char *path) {
  FILE *fp = fopen(path, "rb");
  if (fp == NULL) {
    return NULL;
  }
  char *buf = NULL;
  long n = -1;
  if (fseek(fp, 0, SEEK_END) == 0 && (n = ftell(fp)) >= 0 && fseek(fp, 0, SEEK_SET) == 0) {
    buf = malloc((size_t)n + 1);
    if (buf != NULL && fread(buf, 1, (size_t)n, fp) != (size_t)n) {
      free(buf);
      buf = NULL;
    }
  }
  if (buf != NULL) {
    buf[n] = '\0';
  }
  fclose(fp);
  return buf;
}

#endif /* GD_TEST_TMPDIR_H */
