/* The core's clock while it runs: a chain of dependent integer adds retires
   one per cycle, so adds per second are cycles per second. */
#include <stdio.h>
#include <time.h>
int main(void) {
  long x = 1;
  const long n = 20000000;
  struct timespec a, b;
  clock_gettime(CLOCK_MONOTONIC, &a);
  for (long i = 0; i < n; i++) __asm__ volatile(".rept 100\n add %0, %0\n .endr" : "+r"(x));
  clock_gettime(CLOCK_MONOTONIC, &b);
  const double s = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
  printf("%.3f\n", (double)n * 100.0 / s / 1e9);
  return (int)(x & 1);
}
