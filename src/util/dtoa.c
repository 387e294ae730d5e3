/* dtoa.c - a double as the shortest decimal that reads back to the same double.
 *
 * printf's "%.17g" always reads back but writes 17 digits ("0.0030000000000000001"), and is
 * slow (a big-number conversion per call, under the locale); "%.10g" is short and loses
 * bits. ddh_dtoa writes the fewest significant digits that strtod (any correctly rounding
 * reader: glibc, Python, NumPy, MATLAB) turns back into the same bits, in the C locale's
 * form, about twenty times faster than printf.
 *
 * The method. Every decimal within half an ulp of x = m 2^q (the rounding interval,
 * narrower below x when x is a power of two) reads back as x; the shortest of them is the
 * one with the most trailing zeros at any fixed decimal scale, and of those the nearest x.
 * x is scaled by a 128-bit power of ten 10^j ~ P 2^b (|error| < 2^-118, from a table made
 * once) into X = x 10^j, a 64.64 fixed-point number, and the interval into integers a..b
 * (less the arithmetic's error, 2^-44 of a unit; an edge that is exactly a decimal, a tie
 * that readers round to the even mantissa, is checked in integers).
 * - Every double but a power of two (regular): j is chosen from the exponent alone so that
 *   the ulp is 1.001 to 9.99 units. The interval then holds at least one integer and at
 *   most one multiple of ten: that multiple if there is one, else X rounded. One
 *   multiplication, no search.
 * - A power of two: X is given 17 digits, and the multiples of 10, 100, ... in the
 *   interval are searched by halving steps.
 * Then the digits: four at a time from a table of the 10 000 groups, placed with 8-byte
 * stores. Only a decimal inside the interval by less than the error (never seen) is passed
 * over, for one digit more than a shortest algorithm with exact arithmetic (Steele & White,
 * Ryu) would write. That every number reads back, and has no more digits than the fewest of
 * printf's %.*g that do, is checked by test_units (random bit patterns, short decimals, the
 * neighbours of powers of two and of ten) and by the fuzz_dtoa target (any bit pattern). */
#define _POSIX_C_SOURCE 200809L
#include "base.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <string.h>

__extension__ typedef unsigned __int128 u128;

/* 10^j ~ pow_p[j - POW_LO] 2^pow_b[j - POW_LO], P normalized to [2^127, 2^128) */
#define POW_LO (-300)
#define POW_HI 345
static u128 pow_p[POW_HI - POW_LO + 1];
static int pow_b[POW_HI - POW_LO + 1];
static uint32_t quad[10000];
static pthread_once_t pow_once = PTHREAD_ONCE_INIT;
static atomic_bool pow_ready;

static void pow_init(void) {
  const int z = -POW_LO;
  pow_p[z] = (u128)1 << 127;
  pow_b[z] = -127;
  for (int j = 1; j <= POW_HI; j++) { /* times ten, renormalized (truncating) */
    u128 p = pow_p[z + j - 1];
    u128 lo = (u128)(uint64_t)p * 10u, hi = (u128)(uint64_t)(p >> 64) * 10u;
    uint64_t r0 = (uint64_t)lo;
    u128 mid = (lo >> 64) + (uint64_t)hi;
    uint64_t r1 = (uint64_t)mid, r2 = (uint64_t)(hi >> 64) + (uint64_t)(mid >> 64);
    int s = 64 - __builtin_clzll(r2); /* r2 > 0: the product is >= 2^130 */
    pow_p[z + j] = ((((u128)r2 << 64) | r1) << (64 - s)) | (r0 >> s);
    pow_b[z + j] = pow_b[z + j - 1] + s;
  }
  for (int j = -1; j >= POW_LO; j--) { /* divided by ten: floor(P 2^s / 10), 3 or 4 bits up */
    u128 p = pow_p[z + j + 1];
    int s = p < (((u128)5 << 125)) ? 4 : 3; /* P < 0.625 2^128: four bits keep it < 2^128 */
    uint64_t n1 = (uint64_t)(p >> 64), n0 = (uint64_t)p;
    uint64_t a2 = n1 >> (64 - s), a1 = (n1 << s) | (n0 >> (64 - s)), a0 = n0 << s;
    u128 cur = ((u128)(a2 % 10u) << 64) | a1;
    uint64_t q1 = (uint64_t)(cur / 10u);
    cur = ((u128)(uint64_t)(cur % 10u) << 64) | a0;
    uint64_t q0 = (uint64_t)(cur / 10u);
    pow_p[z + j] = ((u128)q1 << 64) | q0;
    pow_b[z + j] = pow_b[z + j + 1] - s;
  }
  for (uint32_t v = 0; v < 10000; v++) { /* the four ASCII digits of v, the first lowest */
    quad[v] = (uint32_t)('0' + v / 1000) | (uint32_t)('0' + v / 100 % 10) << 8 |
              (uint32_t)('0' + v / 10 % 10) << 16 | (uint32_t)('0' + v % 10) << 24;
  }
  atomic_store_explicit(&pow_ready, true, memory_order_release);
}

static const char digit_pairs[] = "00010203040506070809101112131415161718192021222324"
                                  "25262728293031323334353637383940414243444546474849"
                                  "50515253545556575859606162636465666768697071727374"
                                  "75767778798081828384858687888990919293949596979899";

static const uint64_t pow10_u64[20] = {
    UINT64_C(1), UINT64_C(10), UINT64_C(100), UINT64_C(1000), UINT64_C(10000), UINT64_C(100000),
    UINT64_C(1000000), UINT64_C(10000000), UINT64_C(100000000), UINT64_C(1000000000),
    UINT64_C(10000000000), UINT64_C(100000000000), UINT64_C(1000000000000),
    UINT64_C(10000000000000), UINT64_C(100000000000000), UINT64_C(1000000000000000),
    UINT64_C(10000000000000000), UINT64_C(100000000000000000),
    UINT64_C(1000000000000000000), UINT64_C(10000000000000000000)};

/* the word's bytes at p, its lowest first */
static inline void put8(char *p, uint64_t w) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  w = __builtin_bswap64(w);
#endif
  memcpy(p, &w, sizeof w);
}

static int floor_div(int a, int d) {
  return a >= 0 ? a / d : -((-a + d - 1) / d);
}

/* x 10^j as 64.64 fixed point, for x = m 2^q */
static inline u128 scaled(uint64_t m, int q, int j) {
  u128 p = pow_p[j - POW_LO];
  u128 lo = (u128)m * (uint64_t)p, hi = (u128)m * (uint64_t)(p >> 64);
  uint64_t r0 = (uint64_t)lo;
  u128 mid = (lo >> 64) + (uint64_t)hi;
  uint64_t r1 = (uint64_t)mid, r2 = (uint64_t)(hi >> 64) + (uint64_t)(mid >> 64);
  int sh = -(q + pow_b[j - POW_LO] + 64); /* about 55 .. 64 */
  if (sh >= 64) {
    return (((u128)r2 << 64) | r1) >> (sh - 64);
  }
  return ((((u128)r2 << 64) | r1) << (64 - sh)) | (r0 >> sh);
}

static u128 dist(u128 x, uint64_t c) {
  u128 cx = (u128)c << 64;
  return cx > x ? cx - x : x - cx;
}

/* Is cand 10^t exactly the midpoint between x = m 2^qu and its neighbour above (below = 0)
 * or below? Such a tie reads back as the neighbour with the even mantissa. */
static bool exact_midpoint(uint64_t m, int qu, bool below, bool lower_closer, uint64_t cand,
                           int t) {
  uint64_t odd = below ? (lower_closer ? 4 * m - 1 : 2 * m - 1) : 2 * m + 1;
  int e2 = below && lower_closer ? qu - 2 : qu - 1; /* the midpoint is odd 2^e2 */
  if (cand == 0) {
    return false;
  }
  int v = __builtin_ctzll(cand); /* cand 10^t = c 5^(f + t) 2^(v + t), c prime to 10 */
  uint64_t c = cand >> v;
  int f = 0;
  while (c % 5u == 0) {
    c /= 5u;
    f++;
  }
  if (f + t < 0 || v + t != e2) {
    return false;
  }
  u128 w = c;
  for (int i = 0; i < f + t; i++) {
    w *= 5u;
    if (w > odd) {
      return false;
    }
  }
  return w == odd;
}

/* A decimal of at most 17 significant digits, as the writer takes it: the first digit, the
 * sixteen after it as two words of eight ASCII digits (the earliest in the lowest byte),
 * how many of the seventeen are significant, and the first one's exponent. */
typedef struct {
  uint64_t w1, w2;
  int nd, e;
  char lead;
} decimal17;

/* d 10^e10 (10^16 <= d < 10^17) as a decimal17: its trailing zeros are the '0' bytes at
 * the words' top */
static inline decimal17 digits17(uint64_t d, int e10) {
  decimal17 o;
  uint64_t hi = d / 100000000u, lead = hi / 100000000u; /* the first 9 digits, the first */
  uint32_t h8 = (uint32_t)(hi - lead * 100000000u), l8 = (uint32_t)(d - hi * 100000000u);
  uint32_t h4 = h8 / 10000u, l4 = l8 / 10000u;
  o.w1 = quad[h4] | (uint64_t)quad[h8 - h4 * 10000u] << 32;
  o.w2 = quad[l4] | (uint64_t)quad[l8 - l4 * 10000u] << 32;
  o.lead = (char)('0' + lead);
  const uint64_t zeros = UINT64_C(0x3030303030303030);
  uint64_t z2 = o.w2 ^ zeros, z1 = o.w1 ^ zeros;
  int tz = z2 ? __builtin_clzll(z2) >> 3 : z1 ? 8 + (__builtin_clzll(z1) >> 3) : 16;
  o.nd = 17 - tz;
  o.e = e10 + 16;
  return o;
}

/* the decimal written at s with stores only (bytes past the end are scratch); the end
 * returned */
static inline char *place(char *s, decimal17 d) {
  int e = d.e, nd = d.nd;
  /* fixed from 1e-4 up to 1e16, as Python's repr writes a float */
  if (e >= -4 && e < 16) {
    if (e < 0) {
      memcpy(s, "0.000000", 8);
      s += 1 - e;
      s[0] = d.lead;
      put8(s + 1, d.w1);
      put8(s + 9, d.w2);
      return s + nd;
    }
    s[0] = d.lead;
    put8(s + 1, d.w1);
    put8(s + 9, d.w2);
    if (nd <= e + 1) {
      return s + e + 1;
    }
    /* the point after e + 1 digits: the words from digit e + 1 on */
    u128 w = ((u128)d.w2 << 64) | d.w1;
    w >>= 8 * e;
    s[e + 1] = '.';
    put8(s + e + 2, (uint64_t)w);
    put8(s + e + 10, (uint64_t)(w >> 64));
    return s + nd + 1;
  }
  int ae = e < 0 ? -e : e;
  s[0] = d.lead;
  s[1] = '.';
  put8(s + 2, d.w1);
  put8(s + 10, d.w2);
  s += nd > 1 ? nd + 1 : 1;
  *s++ = 'e';
  *s++ = e < 0 ? '-' : '+';
  if (ae >= 100) {
    *s++ = (char)('0' + ae / 100);
    ae %= 100;
  }
  memcpy(s, digit_pairs + 2 * ae, 2);
  return s + 2;
}

/* sig 10^e10 (0 < sig < 10^18) as a decimal17 */
static decimal17 normalized(uint64_t sig, int e10) {
  if (sig >= pow10_u64[17]) { /* 10^17 from rounding up: a trailing zero */
    sig /= 10u;
    e10++;
  }
  int nd = ((64 - __builtin_clzll(sig)) * 1233) >> 12; /* sig's digits */
  nd += sig >= pow10_u64[nd];
  return digits17(sig * pow10_u64[17 - nd], e10 + nd - 17);
}

/* x = m 2^qu whose neighbours are an ulp away on both sides (every double but the powers of
 * two, whose lower neighbour is half as far). At the scale 10^j with u = 2^qu 10^j in
 * [1.001, 9.99] (j = -floor(qu log10 2), exact over the doubles' exponents), the integers
 * within half an ulp of X = x 10^j are a run shorter than ten and longer than one: a
 * multiple of ten among them is the only one, and the shortest; else the nearest, X
 * rounded, is. An edge of the interval is a decimal only for qu > 0: below, the midpoint
 * odd 2^(qu-1) 10^j has a factor 2^(qu-1+j), qu - 1 + j < 0. The result, sig 10^-j, has
 * sig < 10^17, and 16 or 17 digits for a normal m >= 2^52 (X >= 2^52). */
static inline uint64_t regular(uint64_t m, int qu, int *e10) {
  int j = 400 - ((qu * 78913 + (400 << 18)) >> 18); /* a non-negative shift: a floor */
  /* X = m P 2^(qu + b) and half an ulp, P 2^(qu + b - 1), with the shifts the range of j
   * leaves (sh = -(qu + b + 64) is 60 .. 63), in 64-bit parts */
  u128 p = pow_p[j - POW_LO];
  uint64_t p0 = (uint64_t)p, p1 = (uint64_t)(p >> 64);
  u128 lo = (u128)m * p0, hi = (u128)m * p1;
  u128 mid = (lo >> 64) + (uint64_t)hi;
  uint64_t r0 = (uint64_t)lo, r1 = (uint64_t)mid, r2 = (uint64_t)(hi >> 64) + (uint64_t)(mid >> 64);
  unsigned sh = (unsigned)-(qu + pow_b[j - POW_LO] + 64) & 63u, up = 64u - sh; /* up 1 .. 4 */
  u128 x = ((u128)((r2 << up) | (r1 >> sh)) << 64) | ((r1 << up) | (r0 >> sh));
  unsigned hs = sh + 1u; /* 61 .. 64: half = P >> hs */
  u128 half = hs == 64u ? (u128)p1 : ((u128)(p1 >> hs) << 64) | ((p1 << (64u - hs)) | (p0 >> hs));
  const u128 eps = (u128)1 << 20;
  u128 lowb = x - (half - eps);
  uint64_t a = (uint64_t)(lowb >> 64) + ((uint64_t)lowb != 0), b = (uint64_t)((x + half - eps) >> 64);
  if (qu > 0 && (m & 1u) == 0) {
    if (x - ((u128)(a - 1) << 64) <= half + eps && exact_midpoint(m, qu, true, false, a - 1, -j)) {
      a--;
    }
    if (((u128)(b + 1) << 64) - x <= half + eps && exact_midpoint(m, qu, false, false, b + 1, -j)) {
      b++;
    }
  }
  uint64_t c10 = b / 10u * 10u, r = (uint64_t)((x + ((u128)1 << 63)) >> 64);
  r = r < a ? a : r > b ? b : r;
  *e10 = -j;
  return c10 >= a ? c10 : r;
}

/* a power of two: the interval is narrower below, and the integers in it at the scale of
 * 17 digits may hold several multiples of ten, of a hundred, ...: the most trailing zeros
 * any of them has, and of those the one nearest X */
static decimal17 power_of_two(uint64_t m, int qu) {
  int lz = __builtin_clzll(m) - 11; /* m to [2^52, 2^53) */
  uint64_t mn = m << lz;
  int q = qu - lz;
  int k = floor_div((q + 52) * 78913, 1 << 18); /* floor(log10 x), or one less */
  u128 x = scaled(mn, q, 16 - k);
  if ((uint64_t)(x >> 64) >= UINT64_C(100000000000000000)) {
    k++;
    x = scaled(mn, q, 16 - k);
  } else if ((uint64_t)(x >> 64) < UINT64_C(10000000000000000)) { /* the estimate's edge */
    k--;
    x = scaled(mn, q, 16 - k);
  }
  /* half an ulp above and a quarter below, in the same scale, less the arithmetic's error */
  int j = 16 - k;
  int sh = -(pow_b[j - POW_LO] + qu - 1 + 64);
  u128 half = sh >= 128 ? 0 : sh > 0 ? pow_p[j - POW_LO] >> sh : pow_p[j - POW_LO];
  const u128 eps = (u128)1 << 20;
  u128 hdown = half >> 1;
  u128 up = half > eps ? half - eps : 0;
  u128 down = hdown > eps ? hdown - eps : 0;
  bool even = (m & 1u) == 0;
  /* the integers a .. b that read back as x (a <= round(X) <= b) */
  u128 lowb = x - down;
  uint64_t a = (uint64_t)(lowb >> 64) + ((uint64_t)lowb != 0), b = (uint64_t)((x + up) >> 64);
  if ((even & (x - ((u128)(a - 1) << 64) <= hdown + eps)) &&
      exact_midpoint(m, qu, true, true, a - 1, k - 16)) {
    a--;
  }
  if ((even & (((u128)(b + 1) << 64) - x <= half + eps)) &&
      exact_midpoint(m, qu, false, true, b + 1, k - 16)) {
    b++;
  }
  /* the largest t with a multiple of 10^t in [a, b], found by halving steps */
  uint64_t lo = a - 1, hi = b, p = 1;
  if (lo / 10u < hi / 10u) {
#define DDH_DTOA_STEP(pow)                                                                      \
  if (lo / (pow) < hi / (pow)) {                                                                \
    lo /= (pow), hi /= (pow), p *= (pow);                                                       \
  }
    DDH_DTOA_STEP(UINT64_C(10000000000000000))
    DDH_DTOA_STEP(UINT64_C(100000000))
    DDH_DTOA_STEP(UINT64_C(10000))
    DDH_DTOA_STEP(UINT64_C(100))
    DDH_DTOA_STEP(UINT64_C(10))
#undef DDH_DTOA_STEP
  }
  /* of the multiples of p in [a, b], the one nearest X (for p = 1, X rounded) */
  uint64_t best = hi * p;
  if (p == 1) {
    best = (uint64_t)((x + ((u128)1 << 63)) >> 64);
  }
  while (p > 1 && best - p >= a && dist(x, best - p) < dist(x, best)) {
    best -= p;
  }
  return normalized(best, k - 16);
}

/* v's decimal; false for zero, an infinity or a NaN */
static inline bool decimal_of(uint64_t bits, decimal17 *d) {
  int be = (int)((bits >> 52) & 0x7ff);
  uint64_t frac = bits & ((UINT64_C(1) << 52) - 1);
  if (be == 0x7ff || (be == 0 && frac == 0)) {
    return false;
  }
  int qu = be - 1075, e10; /* the ulp is 2^qu */
  if (be > 1 && frac == 0) {
    *d = power_of_two(UINT64_C(1) << 52, qu);
  } else if (be == 0) { /* subnormal: fewer digits */
    uint64_t sig = regular(frac, -1074, &e10);
    *d = normalized(sig, e10);
  } else {
    uint64_t sig = regular(frac | (UINT64_C(1) << 52), qu, &e10);
    bool short16 = sig < pow10_u64[16];
    *d = digits17(short16 ? sig * 10u : sig, short16 ? e10 - 1 : e10);
  }
  return true;
}

/* zero, an infinity or a NaN ("nan", never "-nan") */
static int special(uint64_t bits, char *out) {
  bool nan = (bits & ~(UINT64_C(1) << 63)) > (UINT64_C(0x7ff) << 52);
  char *s = out;
  if ((bits >> 63) && !nan) {
    *s++ = '-';
  }
  const char *t = nan ? "nan" : (bits << 1) ? "inf" : "0";
  size_t n = strlen(t);
  memcpy(s, t, n + 1);
  return (int)(s - out + (ptrdiff_t)n);
}

static void ensure_table(void) {
  if (!atomic_load_explicit(&pow_ready, memory_order_acquire)) {
    pthread_once(&pow_once, pow_init);
  }
}

int ddh_dtoa(double v, char *out) {
  ensure_table();
  uint64_t bits;
  memcpy(&bits, &v, sizeof bits);
  decimal17 d;
  if (!decimal_of(bits, &d)) {
    return special(bits, out);
  }
  char *s = out;
  if (bits >> 63) {
    *s++ = '-';
  }
  s = place(s, d);
  *s = '\0';
  return (int)(s - out);
}

int ddh_dtoa_fields(const double *v, int n, char *out) {
  ensure_table();
  char *s = out;
  for (int i = 0; i < n; i++) {
    if (i > 0) {
      *s++ = ',';
    }
    uint64_t bits;
    memcpy(&bits, &v[i], sizeof bits);
    decimal17 d;
    if (!decimal_of(bits, &d)) {
      bool nan = (bits & ~(UINT64_C(1) << 63)) > (UINT64_C(0x7ff) << 52);
      s += nan ? 0 : special(bits, s);
      continue;
    }
    *s = '-';
    s = place(s + (bits >> 63), d);
  }
  *s = '\0';
  return (int)(s - out);
}
