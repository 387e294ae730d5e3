/* test_alloc.c - nothing in libddh allocates while a simulation advances: the step, the
 * derivatives, events, output evaluation and the ledger work in memory made at creation.
 * The test is linked with --wrap=malloc,calloc,realloc, so every allocation libddh makes
 * passes through the counters below (CVODE allocates at creation only, by its design). */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <stdlib.h>

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t s);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t s);
void *__wrap_realloc(void *p, size_t n);

static int counting;
static long allocations;

void *__wrap_malloc(size_t n) {
  allocations += counting;
  return __real_malloc(n);
}
void *__wrap_calloc(size_t n, size_t s) {
  allocations += counting;
  return __real_calloc(n, s);
}
void *__wrap_realloc(void *p, size_t n) {
  allocations += counting;
  return __real_realloc(p, n);
}

static void run_without_allocating(const char *name) {
  ddh_model *m = tu_load(name, NULL);
  ddh_data *d = NULL;
  ddh_error err = {0};
  assert_int_equal(ddh_data_create(m, &d, &err), DDH_OK);
  /* a first run, so that everything lazily made is made */
  assert_int_equal(ddh_simulate(m, d, NULL, tu_count_sample, &(long){0}, &err), DDH_OK);
  long samples = 0;
  double y[1024];
  assert_true(ddh_output_count(m) <= 1024);
  ddh_energy e;
  allocations = 0;
  counting = 1;
  ddh_status st = ddh_simulate(m, d, NULL, tu_count_sample, &samples, &err);
  ddh_status so = ddh_outputs(m, d, y);
  ddh_status se = ddh_energy_get(m, d, &e);
  counting = 0;
  assert_int_equal(st, DDH_OK);
  assert_int_equal(so, DDH_OK);
  assert_int_equal(se, DDH_OK);
  print_message("%s: %ld output samples, %ld allocations while running\n", name, samples,
                allocations);
  assert_true(samples > 1000);
  assert_int_equal(allocations, 0);
  /* the counter works: creating data allocates */
  ddh_data *d2 = NULL;
  counting = 1;
  assert_int_equal(ddh_data_create(m, &d2, &err), DDH_OK);
  counting = 0;
  assert_true(allocations > 0);
  ddh_data_free(d2);
  ddh_data_free(d);
  ddh_model_free(m);
}

static void test_no_allocation_prototype2(void **state) {
  (void)state;
  run_without_allocating("prototype2");
}

static void test_no_allocation_prototype1(void **state) {
  (void)state;
  run_without_allocating("prototype1");
}

/* at any N: 8 units; 4 units on a DC bus (one block by KLU); drives in the loop */
static void test_no_allocation_machines(void **state) {
  (void)state;
  run_without_allocating("bench/zones-8");
  run_without_allocating("bench/zones-bus-4");
  run_without_allocating("two-zones-bus");
}

static void test_no_allocation_drives(void **state) {
  (void)state;
  run_without_allocating("bench/zones-position-2");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_no_allocation_prototype2),
      cmocka_unit_test(test_no_allocation_prototype1),
      cmocka_unit_test(test_no_allocation_machines),
      cmocka_unit_test(test_no_allocation_drives),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
