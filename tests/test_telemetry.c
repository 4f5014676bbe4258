/* Telemetry: the number formatter behind CSV, the ring buffer, the statistics window. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "telemetry.h"

static void test_format_matches_printf(void **state)
{
    (void)state;
    const double fixed[] = {0.0, 1.0, -1.0, 0.1, 0.36, 123456789.0, 1234567890.0, 12345678901.0, 1e-5, 1e-6,
                            9.9999999999, 0.00012345, -2.5e-300, 1.7e308, 3.141592653589793, 1e10, 1e9, 99999.5,
                            0.30000000000000004};
    char a[64], b[64];
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++) {
        tm_format_double(a, fixed[i]);
        snprintf(b, sizeof b, "%.10g", fixed[i]);
        if (strcmp(a, b) != 0)
            fail_msg("%.17g: got '%s', printf '%s'", fixed[i], a, b);
    }
    /* random values: always within 1e-10 relative, and nearly always printf's exact text */
    uint64_t seed = 7;
    int same = 0, total = 200000;
    for (int i = 0; i < total; i++) {
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        double mant = (double)(seed >> 11) / 9007199254740992.0;
        int ex = (int)((seed >> 3) % 40) - 20;
        double v = (seed & 1 ? -1 : 1) * mant * pow(10.0, ex);
        tm_format_double(a, v);
        snprintf(b, sizeof b, "%.10g", v);
        double back = strtod(a, NULL);
        if (!(fabs(back - v) <= 6e-10 * fabs(v)))
            fail_msg("%.17g: '%s' reads back as %.17g", v, a, back);
        same += strcmp(a, b) == 0;
    }
    print_message("%d of %d random values formatted exactly as printf %%.10g\n", same, total);
    assert_true(same > total * 99 / 100);
    tm_format_double(a, NAN);
    assert_string_equal(a, "nan");
    tm_format_double(a, -INFINITY);
    assert_string_equal(a, "-inf");
}

static void test_ring(void **state)
{
    (void)state;
    TmRing ring;
    assert_int_equal(tm_ring_init(&ring, 4), 0);
    assert_null(tm_ring_get(&ring, 0));
    TmSample s = {{0}};
    for (int i = 0; i < 10; i++) {
        s.v[TM_T] = i;
        tm_ring_push(&ring, &s);
    }
    assert_int_equal(ring.count, 4);
    for (int i = 0; i < 4; i++)
        assert_true(tm_ring_get(&ring, (size_t)i)->v[TM_T] == 6 + i);
    assert_null(tm_ring_get(&ring, 4));
    tm_ring_claim(&ring)->v[TM_T] = 10; /* filled in place: the newest, the oldest dropped */
    assert_true(tm_ring_get(&ring, 0)->v[TM_T] == 7 && tm_ring_get(&ring, 3)->v[TM_T] == 10);
    tm_ring_clear(&ring);
    assert_int_equal(ring.count, 0);
    tm_ring_free(&ring);
}

/* The CSV: the header, then each row as its numbers formatted one by one, across the many writes
 * of its buffer that a long log takes. */
static void test_log_rows(void **state)
{
    (void)state;
    char path[] = "/tmp/rr_test_log_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    TmLog log = {0};
    char err[256];
    assert_int_equal(tm_log_open(&log, path, 0.0, false, err, sizeof err), 0);
    const int rows = 3000;
    size_t cap = (size_t)rows * TM_LOG_ROW_MAX + 4096, n = 0;
    char *want = malloc(cap), *got = malloc(cap);
    assert_non_null(want);
    assert_non_null(got);
    for (int i = 0; i < TM_COUNT; i++)
        n += (size_t)snprintf(want + n, cap - n, "%s%s", i ? "," : "", telemetry_columns[i].name);
    want[n++] = '\n';
    const double special[] = {0.0, -0.0, 1.0, -2.5, NAN, INFINITY, -INFINITY, 1e-300, 0.36};
    uint64_t seed = 11;
    for (int r = 0; r < rows; r++) {
        TmSample s;
        for (int i = 0; i < TM_COUNT; i++) {
            seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
            double mant = (double)(seed >> 11) / 9007199254740992.0 - 0.5;
            s.v[i] = (seed >> 60) < 9 ? special[seed >> 60] : mant * pow(10.0, (int)((seed >> 3) % 30) - 15);
            n += (size_t)tm_format_double(want + n, s.v[i]);
            want[n++] = i < TM_COUNT - 1 ? ',' : '\n';
        }
        tm_log_row(&log, &s);
    }
    assert_int_equal(log.rows, rows);
    assert_int_equal(tm_log_close(&log), 0);
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    size_t len = fread(got, 1, cap, fp);
    fclose(fp);
    unlink(path);
    assert_true(n > 16 * TM_LOG_BUF);
    assert_int_equal(len, n);
    assert_memory_equal(got, want, n);
    free(want);
    free(got);
}

static void test_stats(void **state)
{
    (void)state;
    TmStats st;
    tm_stats_reset(&st);
    TmSample s = {{0}};
    const double xs[] = {2, 4, 4, 4, 5, 5, 7, 9};
    for (int i = 0; i < 8; i++) {
        s.v[TM_THETA] = xs[i] + 1e9; /* a large offset must not cost precision (Welford) */
        tm_stats_add(&st, &s);
    }
    assert_true(fabs(st.mean[TM_THETA] - (5 + 1e9)) < 1e-6);
    assert_true(fabs(tm_stats_std(&st, TM_THETA) - sqrt(32.0 / 7.0)) < 1e-6);
    assert_true(st.min[TM_THETA] == 2 + 1e9 && st.max[TM_THETA] == 9 + 1e9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_format_matches_printf),
        cmocka_unit_test(test_ring),
        cmocka_unit_test(test_log_rows),
        cmocka_unit_test(test_stats),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
