/* Telemetry: the number formatter behind CSV (numfmt.h), the CSV read back, the ring buffer, the
 * statistics window. */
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

#include "sim.h"
#include "telemetry.h"

static uint64_t rng_next(uint64_t *seed)
{
    *seed = *seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return *seed;
}

/* Any double, its bits at random: every exponent, subnormals, both signs (NaNs and infinities
 * skipped: they are checked by name). */
static double random_double(uint64_t *seed)
{
    for (;;) {
        uint64_t bits = rng_next(seed) ^ (rng_next(seed) >> 29);
        double v;
        memcpy(&v, &bits, sizeof v);
        if (isfinite(v))
            return v;
    }
}

static bool same_bits(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* The shortest text that reads back to the same double (digits 0), and printf's %.Ng (digits N);
 * -0, the largest finite values, infinities and NaN by name.  The hand-written %.10g formatter
 * before it wrote -0 as "0" and finite values above 1.7e308 as "inf". */
static void test_format_round_trip(void **state)
{
    (void)state;
    char a[NUMFMT_MAX], b[400];
    static const struct {
        double v;
        const char *text;
    } named[] = {
        {0.0, "0"}, {-0.0, "-0"}, {1.0, "1"}, {0.1, "0.1"}, {0.30000000000000004, "0.30000000000000004"},
        {1e-5, "1e-05"}, {0.36, "0.36"}, {1.75e308, "1.75e+308"}, {1.7976931348623157e308, "1.7976931348623157e+308"},
        {-2.2250738585072014e-308, "-2.2250738585072014e-308"}, {5e-324, "5e-324"}, {INFINITY, "inf"},
        {-INFINITY, "-inf"}, {NAN, "nan"}, {-NAN, "nan"},
    };
    for (size_t i = 0; i < sizeof named / sizeof named[0]; i++) {
        assert_int_equal(numfmt_double(a, named[i].v, 0), (int)strlen(named[i].text));
        if (strcmp(a, named[i].text) != 0)
            fail_msg("%.17g: got '%s', want '%s'", named[i].v, a, named[i].text);
    }
    uint64_t seed = 7;
    for (int i = 0; i < 200000; i++) {
        double v = random_double(&seed);
        int n = numfmt_double(a, v, 0);
        assert_true(n > 0 && n < NUMFMT_MAX);
        double back = strtod(a, NULL);
        if (!same_bits(back, v))
            fail_msg("%.17g: '%s' reads back as %.17g", v, a, back);
        /* shortest: one significant digit fewer no longer reads back */
        char mant[NUMFMT_MAX];
        int sig = 0;
        for (const char *p = a; *p && *p != 'e'; p++)
            if (*p >= '0' && *p <= '9' && (sig || *p != '0')) /* leading zeros do not count */
                mant[sig++] = *p;
        while (sig > 0 && mant[sig - 1] == '0') /* nor trailing ones: 3898059323019770 has 15 */
            sig--;
        if (sig > 1) {
            snprintf(b, sizeof b, "%.*g", sig - 1, v);
            if (same_bits(strtod(b, NULL), v))
                fail_msg("%.17g: '%s' is not the shortest ('%s' reads back too)", v, a, b);
        }
        /* N digits: printf's text exactly */
        int digits = 1 + (int)(rng_next(&seed) % NUMFMT_DIGITS);
        numfmt_double(a, v, digits);
        snprintf(b, sizeof b, "%.*g", digits, v);
        if (strcmp(a, b) != 0)
            fail_msg("%.17g with %d digits: got '%s', printf '%s'", v, digits, a, b);
    }
    numfmt_double(a, -0.0, 10);
    assert_string_equal(a, "-0");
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

/* A log on a new temporary file; PATH is its mkstemp template, then its name. */
static void open_temp_log(TmLog *log, char *path, const TmLogFormat *format)
{
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    char err[256];
    *log = (TmLog){0};
    assert_int_equal(tm_log_open(log, path, 0.0, format, false, err, sizeof err), 0);
}

/* The CSV: the header, then each row as its numbers formatted one by one, across the many writes
 * of its buffer that a long log takes. */
static void test_log_rows(void **state)
{
    (void)state;
    char path[] = "/tmp/rr_test_log_XXXXXX";
    TmLog log;
    open_temp_log(&log, path, NULL);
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
            n += (size_t)numfmt_double(want + n, s.v[i], 0);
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

/* Splits LINE (NUL-ended, no newline) at commas into at most max fields; returns how many. */
static int split_csv(char *line, char **fields, int max)
{
    int n = 0;
    for (char *p = line; n < max;) {
        fields[n++] = p;
        p = strchr(p, ',');
        if (!p)
            break;
        *p++ = '\0';
    }
    return n;
}

/* Writes ROWS samples of random doubles (and -0, the largest finite, infinities, NaN) through a log
 * with FORMAT, reads the file back with strtod and compares every value bit for bit (digits 0), or
 * within the digits' rounding.  The header names the chosen columns, in their order. */
static void log_and_read_back(const TmLogFormat *format, int rows)
{
    char path[] = "/tmp/rr_test_back_XXXXXX";
    TmLog log;
    open_temp_log(&log, path, format);
    TmSample *samples = malloc((size_t)rows * sizeof *samples);
    assert_non_null(samples);
    const double special[] = {-0.0, 1.7976931348623157e308, -1.75e308, 5e-324, INFINITY, -INFINITY, NAN, 0.1};
    uint64_t seed = 3;
    for (int r = 0; r < rows; r++) {
        for (int i = 0; i < TM_COUNT; i++) {
            uint64_t k = rng_next(&seed) >> 59;
            samples[r].v[i] = k < 8 ? special[k] : random_double(&seed);
        }
        tm_log_row(&log, &samples[r]);
    }
    assert_int_equal(tm_log_close(&log), 0);
    int ncols = format && format->ncols ? format->ncols : TM_COUNT;
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    static char line[TM_LOG_ROW_MAX + 2];
    char *fields[TM_COUNT + 1];
    assert_non_null(fgets(line, sizeof line, fp));
    line[strcspn(line, "\n")] = '\0';
    assert_int_equal(split_csv(line, fields, TM_COUNT + 1), ncols);
    for (int k = 0; k < ncols; k++)
        assert_string_equal(fields[k], telemetry_columns[ncols < TM_COUNT ? format->cols[k] : k].name);
    for (int r = 0; r < rows; r++) {
        assert_non_null(fgets(line, sizeof line, fp));
        line[strcspn(line, "\n")] = '\0';
        assert_int_equal(split_csv(line, fields, TM_COUNT + 1), ncols);
        for (int k = 0; k < ncols; k++) {
            double want = samples[r].v[ncols < TM_COUNT ? format->cols[k] : k];
            char *end;
            double got = strtod(fields[k], &end);
            assert_true(*end == '\0');
            bool ok = isnan(want) ? isnan(got)
                      : format && format->digits
                          ? got == want || fabs(got - want) <= 0.5 * pow(10.0, 1 - format->digits) * fabs(want) ||
                                (isinf(got) && fabs(want) > 1e308)
                          : same_bits(got, want);
            if (!ok)
                fail_msg("row %d column %d: wrote %.17g (bits %s), read '%s'", r, k, want,
                         signbit(want) ? "negative" : "positive", fields[k]);
        }
    }
    assert_null(fgets(line, sizeof line, fp));
    fclose(fp);
    unlink(path);
    free(samples);
}

/* A CSV reads back to the very doubles the simulation had: every column, every bit. */
static void test_log_reads_back_bit_exact(void **state)
{
    (void)state;
    log_and_read_back(NULL, 2000);
}

/* `log ... columns a,b` writes those alone, in that order; `digits N` rounds to N digits. */
static void test_log_columns_and_digits(void **state)
{
    (void)state;
    TmLogFormat f = {0};
    char err[256];
    assert_int_equal(tm_log_parse_columns(&f, "theta_dot,t,fn", err, sizeof err), 0);
    assert_int_equal(f.ncols, 3);
    assert_int_equal(f.cols[0], TM_THETA_DOT);
    assert_int_equal(f.cols[1], TM_T);
    assert_int_equal(f.cols[2], TM_FN);
    log_and_read_back(&f, 500);
    f.digits = 6;
    log_and_read_back(&f, 500);
    TmLogFormat all = {.digits = 4};
    log_and_read_back(&all, 100);
    /* bad lists change nothing */
    assert_int_equal(tm_log_parse_columns(&f, "theta,thetta", err, sizeof err), -1);
    assert_non_null(strstr(err, "unknown telemetry column 'thetta'"));
    assert_int_equal(tm_log_parse_columns(&f, "theta,,x", err, sizeof err), -1);
    assert_int_equal(tm_log_parse_columns(&f, "x,theta,x", err, sizeof err), -1);
    assert_non_null(strstr(err, "'x' is named twice"));
    assert_int_equal(tm_log_parse_columns(&f, "theta,", err, sizeof err), -1);
    assert_int_equal(f.ncols, 3);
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

/* A zero in telemetry has no sign: the physics' -0 (the negated exact 0 of the drill torque in a
 * straight run, the lean of an upright shell, a closed port's air force) was written "-0" by the
 * bit-exact CSV, a sign the model does not mean.  Every model, driven and at rest, every step. */
static void test_sample_zeros_unsigned(void **state)
{
    (void)state;
    static const char *const models[] = {"analytic", "arm", "tubes"};
    for (int k = 0; k < 3; k++) {
        Sim sim;
        char err[512];
        assert_int_equal(sim_init(&sim, err, sizeof err), 0);
        assert_int_equal(sim_set_model(&sim, models[k], err, sizeof err), 0);
        sim.drive = (Drive){.kind = DRIVE_PULSE, .value = -1.0, .t_on = 0.0, .t_off = 0.3};
        for (int i = 0; i < 600; i++) {
            if (sim_step(&sim, err, sizeof err) != SIM_OK)
                fail_msg("%s: %s", models[k], err);
            TmSample s;
            sim_sample(&sim, &s);
            for (int c = 0; c < TM_COUNT; c++)
                if (s.v[c] == 0.0 && signbit(s.v[c]))
                    fail_msg("%s, t = %g s: column %s is -0", models[k], sim.t, telemetry_columns[c].name);
        }
        sim_free(&sim);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_format_round_trip),
        cmocka_unit_test(test_ring),
        cmocka_unit_test(test_log_rows),
        cmocka_unit_test(test_log_reads_back_bit_exact),
        cmocka_unit_test(test_log_columns_and_digits),
        cmocka_unit_test(test_stats),
        cmocka_unit_test(test_sample_zeros_unsigned),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
