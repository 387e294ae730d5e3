/* test_vectorize.c - the compiler's loop vectorizer against a sum ddh's analyses make: a
 * scalar total over the elements of an array of structs, of one member and of each entry of
 * an array member. GCC 12.2 (Debian 12's) at -O3 with its loop vectorizer gives a wrong total
 * for it (743 for 428 here); CMakeLists.txt builds ddh without that vectorizer (GCC), and
 * this test, built at -O3 with the project's flags, fails if the workaround goes. */
#include <stdio.h>
#include <stdlib.h>

enum { NG = 15 };
typedef struct zone {
  int id;
  double in, out;
  double loss[NG];
  double stored;
} zone;

__attribute__((noinline)) static zone *make(int n) {
  zone *z = calloc((size_t)n, sizeof *z);
  for (int k = 0; z && k < n; k++) {
    z[k].in = 1000.0 * (k + 1);
    z[k].out = 100.0 * (k + 1);
    z[k].stored = k + 0.5;
    for (int g = 0; g < NG; g++) {
      z[k].loss[g] = g;
    }
  }
  return z;
}

int main(void) {
  const int n = 4;
  zone *z = make(n);
  if (!z) {
    return 1;
  }
  double sum = 0.0;
  for (int k = 0; k < n; k++) {
    sum += z[k].stored;
    for (int g = 0; g < NG; g++) {
      sum += z[k].loss[g];
    }
  }
  const double expect = n * (NG * (NG - 1) / 2.0) + n * n / 2.0;
  free(z);
  printf("test_vectorize: the sum is %.3f (exactly %.3f)\n", sum, expect);
  return sum == expect ? 0 : 1;
}
