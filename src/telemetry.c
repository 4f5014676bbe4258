#include "telemetry.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "outfile.h"

const TmColumn telemetry_columns[TM_COUNT] = {
    [TM_T] = {"t", "s", "simulated time"},
    [TM_THETA] = {"theta", "rad", "shell rolling angle"},
    [TM_THETA_DOT] = {"theta_dot", "rad/s", "shell rolling rate"},
    [TM_GAMMA] = {"gamma", "rad", "core angle relative to the shell"},
    [TM_GAMMA_DOT] = {"gamma_dot", "rad/s", "core rate relative to the shell"},
    [TM_PHI] = {"phi", "rad", "core angle from the downward vertical (theta + gamma)"},
    [TM_PHI_DOT] = {"phi_dot", "rad/s", "core angular rate in the world"},
    [TM_TAU] = {"tau", "N m", "drive torque on the core"},
    [TM_X] = {"x", "m", "shell centre along the floor (R theta)"},
    [TM_Y] = {"y", "m", "shell centre height"},
    [TM_V] = {"v", "m/s", "shell centre speed along the floor"},
    [TM_XC] = {"xc", "m", "forwarder core centre, along the floor"},
    [TM_YC] = {"yc", "m", "forwarder core centre, height"},
    [TM_ENERGY] = {"energy", "J", "kinetic plus potential energy"},
    [TM_POWER] = {"power", "W", "drive power minus friction loss"},
    [TM_XF] = {"X", "m", "shell centre on the floor (3D turning model)"},
    [TM_YF] = {"Y", "m", "shell centre on the floor, to the left of the start (3D turning model)"},
    [TM_HEADING] = {"heading", "rad", "heading, counter-clockwise from +X, unwrapped"},
    [TM_LEAN] = {"lean", "rad", "elevation of the axle's left end (negative: leaning left)"},
    [TM_YAW_RATE] = {"yaw_rate", "rad/s", "heading rate"},
    [TM_HT_S] = {"ht_s", "m", "turner core path coordinate (0 front, + towards the left axle end)"},
    [TM_HT_X] = {"ht_x", "m", "turner core in the shell frame, forward"},
    [TM_HT_Y] = {"ht_y", "m", "turner core in the shell frame, along the axle (left)"},
    [TM_HT_Z] = {"ht_z", "m", "turner core in the shell frame, up"},
    [TM_OMEGA_3D] = {"omega_3d", "rad/s", "3D model's rolling rate about the axle"},
    [TM_CORE_SX] = {"core_sx", "m", "core centre in the shell frame, x (tube model)"},
    [TM_CORE_SY] = {"core_sy", "m", "core centre in the shell frame, y (tube model)"},
    [TM_CORE_EDGE] = {"core_edge", "", "tube of the core: 1-4 arcs A1-A4, 5-8 half-spokes H1-H4"},
    [TM_CORE_S] = {"core_s", "m", "core path coordinate along its tube"},
    [TM_CORE_DEV] = {"core_dev", "m", "core centre's distance from its tube's centre line"},
    [TM_G1] = {"g1", "", "gate G1 function: 1 I, 2 II, 3 III"},
    [TM_G2] = {"g2", "", "gate G2 function"},
    [TM_G3] = {"g3", "", "gate G3 function"},
    [TM_G4] = {"g4", "", "gate G4 function"},
    [TM_GPEND] = {"gpend", "", "gates still waiting for the core to clear before closing (bit i-1: Gi)"},
    [TM_P1M] = {"p1m", "", "port P1 mode: 0 O, 1 S, 2 I, 3 T"},
    [TM_P2M] = {"p2m", "", "port P2 mode"},
    [TM_P3M] = {"p3m", "", "port P3 mode"},
    [TM_P4M] = {"p4m", "", "port P4 mode"},
    [TM_P1] = {"p1", "Pa", "port P1 gauge pressure"},
    [TM_P2] = {"p2", "Pa", "port P2 gauge pressure"},
    [TM_P3] = {"p3", "Pa", "port P3 gauge pressure"},
    [TM_P4] = {"p4", "Pa", "port P4 gauge pressure"},
    [TM_PTANK] = {"ptank", "Pa", "air tank gauge pressure"},
    [TM_F_AIR] = {"f_air", "N", "air force on the core along its tube (towards growing core_s)"},
    [TM_S_J1] = {"s_j1", "", "circular sensor at J1"},
    [TM_S_J2] = {"s_j2", "", "circular sensor at J2"},
    [TM_S_J3] = {"s_j3", "", "circular sensor at J3"},
    [TM_S_J4] = {"s_j4", "", "circular sensor at J4"},
    [TM_S_P1] = {"s_p1", "", "circular sensor at P1"},
    [TM_S_P2] = {"s_p2", "", "circular sensor at P2"},
    [TM_S_P3] = {"s_p3", "", "circular sensor at P3"},
    [TM_S_P4] = {"s_p4", "", "circular sensor at P4"},
    [TM_IMU_ATT] = {"imu_att", "rad", "IMU attitude (rolling angle)"},
    [TM_IMU_RATE] = {"imu_rate", "rad/s", "IMU angular rate"},
    [TM_IMU_AX] = {"imu_ax", "m/s^2", "IMU specific force, shell frame x"},
    [TM_IMU_AY] = {"imu_ay", "m/s^2", "IMU specific force, shell frame y"},
    [TM_GRAV_X] = {"grav_x", "", "gravity sensor: direction of gravity in the shell frame, x"},
    [TM_GRAV_Y] = {"grav_y", "", "gravity sensor: direction of gravity in the shell frame, y"},
    [TM_CONTACT] = {"contact", "", "1 while the shell touches the floor"},
    [TM_FN] = {"fn", "N", "normal force of the floor on the shell (analytic: what it needs; < 0: a pull)"},
    [TM_VY] = {"vy", "m/s", "shell centre vertical velocity"},
    [TM_PY] = {"py", "kg m/s", "shell's translational momentum along the vertical (Ms vy)"},
    [TM_GAIT] = {"gait", "", "running gait: 1-based index (gait explain), 0 none"},
    [TM_GAIT_STEP] = {"gait_step", "", "the gait's state, 1-based (gait explain lists them), 0 none"},
    [TM_MODE] = {"mode", "", "Table 2.2 row of the gait's state: 1..5 for a..e, 0 none"},
    [TM_TGAIT] = {"tgait", "", "running turning gait: 1-based (turn-left turn-right heading angular slide-left "
                               "slide-right), 0 none"},
    [TM_TGAIT_STEP] = {"tgait_step", "", "the turning gait's step, 1-based (gait explain lists them), 0 none"},
    [TM_DRILL] = {"drill", "N m", "drilling friction torque of the floor on the shell, about the vertical"},
    [TM_FT] = {"ft", "N", "friction force of the floor on the shell, along +x (analytic: what rolling needs)"},
    [TM_WORK] = {"work", "J", "energy put in by the drive torque and the air since the last reset"},
    [TM_DISSIPATED] = {"dissipated", "J", "energy the modelled frictions took since the last reset"},
};

int telemetry_find(const char *name)
{
    for (int i = 0; i < TM_COUNT; i++)
        if (strcmp(telemetry_columns[i].name, name) == 0)
            return i;
    return -1;
}

/* A ring of some 9 MB is written once round before it wraps, and in 4 kB pages that first round
 * costs two thousand page faults: some 25 ms of a 0.3 s headless run (bench_core) on the benchmark
 * machine.  Linux backs a 2 MB-aligned block it is advised of with 2 MB pages: five faults.  The
 * samples need no zeroing: only those pushed are ever read. */
static void *ring_alloc(size_t bytes)
{
#ifdef MADV_HUGEPAGE
    const size_t huge = (size_t)2 << 20;
    if (bytes >= huge) {
        void *p = aligned_alloc(huge, (bytes + huge - 1) / huge * huge);
        if (p)
            madvise(p, bytes, MADV_HUGEPAGE); /* only advice: 4 kB pages are still correct */
        return p;
    }
#endif
    return malloc(bytes);
}

int tm_ring_init(TmRing *ring, size_t cap)
{
    ring->buf = cap <= SIZE_MAX / sizeof *ring->buf ? ring_alloc(cap * sizeof *ring->buf) : NULL;
    ring->cap = ring->buf ? cap : 0;
    ring->head = ring->count = 0;
    return ring->buf ? 0 : -1;
}

void tm_ring_free(TmRing *ring)
{
    free(ring->buf);
    ring->buf = NULL;
    ring->cap = ring->head = ring->count = 0;
}

void tm_ring_clear(TmRing *ring)
{
    ring->head = ring->count = 0;
}

TmSample *tm_ring_claim(TmRing *ring)
{
    if (!ring->cap)
        return NULL;
    TmSample *slot = &ring->buf[ring->head];
    ring->head = (ring->head + 1) % ring->cap;
    if (ring->count < ring->cap)
        ring->count++;
    return slot;
}

void tm_ring_push(TmRing *ring, const TmSample *s)
{
    TmSample *slot = tm_ring_claim(ring);
    if (slot)
        *slot = *s;
}

const TmSample *tm_ring_get(const TmRing *ring, size_t i)
{
    if (i >= ring->count)
        return NULL;
    return &ring->buf[(ring->head + ring->cap - ring->count + i) % ring->cap];
}

void tm_stats_reset(TmStats *st)
{
    memset(st, 0, sizeof *st);
}

void tm_stats_add(TmStats *st, const TmSample *s)
{
    st->n++;
    double inv_n = 1.0 / (double)st->n;
    for (int i = 0; i < TM_COUNT; i++) {
        double x = s->v[i];
        double d = x - st->mean[i];
        st->mean[i] += d * inv_n;
        st->m2[i] += d * (x - st->mean[i]);
        if (st->n == 1 || x < st->min[i])
            st->min[i] = x;
        if (st->n == 1 || x > st->max[i])
            st->max[i] = x;
    }
}

double tm_stats_std(const TmStats *st, int col)
{
    return st->n > 1 ? sqrt(st->m2[col] / (double)(st->n - 1)) : 0.0;
}

/* A CSV this program wrote starts with a header of column names (all of them, or those chosen). */
bool tm_log_is_csv(const char *head, size_t n)
{
    const char *nl = memchr(head, '\n', n);
    if (!nl || nl == head)
        return false;
    const char *p = head;
    while (p < nl) {
        const char *e = memchr(p, ',', (size_t)(nl - p));
        if (!e)
            e = nl;
        char name[64];
        size_t len = (size_t)(e - p);
        if (len == 0 || len >= sizeof name)
            return false;
        memcpy(name, p, len);
        name[len] = '\0';
        if (telemetry_find(name) < 0)
            return false;
        p = e + 1;
    }
    return true;
}

static const OutfileKind log_kind = {"log", "telemetry CSV", tm_log_is_csv};

int tm_log_open(TmLog *log, const char *path, double every_s, bool force, char *err, size_t errsz)
{
    /* Rows are formatted straight into our own buffer and written TM_LOG_BUF bytes at a time with
     * write(2): nothing is copied twice (a 2000 s run logged every 10 ms writes 58 MB), and a
     * short write is seen where it happened, so the file can be cut back to a whole row. */
    char *buf = malloc(TM_LOG_BUF);
    if (!buf) {
        snprintf(err, errsz, "log: out of memory for the log buffer of '%s'", path);
        return -1;
    }
    int fd = outfile_open(path, &log_kind, force, err, errsz);
    if (fd < 0) {
        free(buf);
        return -1;
    }
    *log = (TmLog){.open = true, .fd = fd, .buf = buf, .every_s = every_s > 0.0 ? every_s : 0.0,
                   .warn_at = TM_LOG_WARN_BYTES};
    snprintf(log->path, sizeof log->path, "%s", path);
    for (int i = 0; i < TM_COUNT; i++) {
        size_t n = strlen(telemetry_columns[i].name);
        if (i)
            log->buf[log->len++] = ',';
        memcpy(log->buf + log->len, telemetry_columns[i].name, n);
        log->len += n;
    }
    log->buf[log->len++] = '\n';
    return 0;
}

/* 10^i for i in [-300, 300], exact to the nearest double (the compiler rounds each literal). */
static const double pow10_table[601] = {
    1e-300, 1e-299, 1e-298, 1e-297, 1e-296, 1e-295, 1e-294, 1e-293, 1e-292, 1e-291, 1e-290, 1e-289, 1e-288,
    1e-287, 1e-286, 1e-285, 1e-284, 1e-283, 1e-282, 1e-281, 1e-280, 1e-279, 1e-278, 1e-277, 1e-276, 1e-275,
    1e-274, 1e-273, 1e-272, 1e-271, 1e-270, 1e-269, 1e-268, 1e-267, 1e-266, 1e-265, 1e-264, 1e-263, 1e-262,
    1e-261, 1e-260, 1e-259, 1e-258, 1e-257, 1e-256, 1e-255, 1e-254, 1e-253, 1e-252, 1e-251, 1e-250, 1e-249,
    1e-248, 1e-247, 1e-246, 1e-245, 1e-244, 1e-243, 1e-242, 1e-241, 1e-240, 1e-239, 1e-238, 1e-237, 1e-236,
    1e-235, 1e-234, 1e-233, 1e-232, 1e-231, 1e-230, 1e-229, 1e-228, 1e-227, 1e-226, 1e-225, 1e-224, 1e-223,
    1e-222, 1e-221, 1e-220, 1e-219, 1e-218, 1e-217, 1e-216, 1e-215, 1e-214, 1e-213, 1e-212, 1e-211, 1e-210,
    1e-209, 1e-208, 1e-207, 1e-206, 1e-205, 1e-204, 1e-203, 1e-202, 1e-201, 1e-200, 1e-199, 1e-198, 1e-197,
    1e-196, 1e-195, 1e-194, 1e-193, 1e-192, 1e-191, 1e-190, 1e-189, 1e-188, 1e-187, 1e-186, 1e-185, 1e-184,
    1e-183, 1e-182, 1e-181, 1e-180, 1e-179, 1e-178, 1e-177, 1e-176, 1e-175, 1e-174, 1e-173, 1e-172, 1e-171,
    1e-170, 1e-169, 1e-168, 1e-167, 1e-166, 1e-165, 1e-164, 1e-163, 1e-162, 1e-161, 1e-160, 1e-159, 1e-158,
    1e-157, 1e-156, 1e-155, 1e-154, 1e-153, 1e-152, 1e-151, 1e-150, 1e-149, 1e-148, 1e-147, 1e-146, 1e-145,
    1e-144, 1e-143, 1e-142, 1e-141, 1e-140, 1e-139, 1e-138, 1e-137, 1e-136, 1e-135, 1e-134, 1e-133, 1e-132,
    1e-131, 1e-130, 1e-129, 1e-128, 1e-127, 1e-126, 1e-125, 1e-124, 1e-123, 1e-122, 1e-121, 1e-120, 1e-119,
    1e-118, 1e-117, 1e-116, 1e-115, 1e-114, 1e-113, 1e-112, 1e-111, 1e-110, 1e-109, 1e-108, 1e-107, 1e-106,
    1e-105, 1e-104, 1e-103, 1e-102, 1e-101, 1e-100, 1e-99, 1e-98, 1e-97, 1e-96, 1e-95, 1e-94, 1e-93, 1e-92,
    1e-91, 1e-90, 1e-89, 1e-88, 1e-87, 1e-86, 1e-85, 1e-84, 1e-83, 1e-82, 1e-81, 1e-80, 1e-79, 1e-78, 1e-77,
    1e-76, 1e-75, 1e-74, 1e-73, 1e-72, 1e-71, 1e-70, 1e-69, 1e-68, 1e-67, 1e-66, 1e-65, 1e-64, 1e-63, 1e-62,
    1e-61, 1e-60, 1e-59, 1e-58, 1e-57, 1e-56, 1e-55, 1e-54, 1e-53, 1e-52, 1e-51, 1e-50, 1e-49, 1e-48, 1e-47,
    1e-46, 1e-45, 1e-44, 1e-43, 1e-42, 1e-41, 1e-40, 1e-39, 1e-38, 1e-37, 1e-36, 1e-35, 1e-34, 1e-33, 1e-32,
    1e-31, 1e-30, 1e-29, 1e-28, 1e-27, 1e-26, 1e-25, 1e-24, 1e-23, 1e-22, 1e-21, 1e-20, 1e-19, 1e-18, 1e-17,
    1e-16, 1e-15, 1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1,
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18,
    1e19, 1e20, 1e21, 1e22, 1e23, 1e24, 1e25, 1e26, 1e27, 1e28, 1e29, 1e30, 1e31, 1e32, 1e33, 1e34, 1e35,
    1e36, 1e37, 1e38, 1e39, 1e40, 1e41, 1e42, 1e43, 1e44, 1e45, 1e46, 1e47, 1e48, 1e49, 1e50, 1e51, 1e52,
    1e53, 1e54, 1e55, 1e56, 1e57, 1e58, 1e59, 1e60, 1e61, 1e62, 1e63, 1e64, 1e65, 1e66, 1e67, 1e68, 1e69,
    1e70, 1e71, 1e72, 1e73, 1e74, 1e75, 1e76, 1e77, 1e78, 1e79, 1e80, 1e81, 1e82, 1e83, 1e84, 1e85, 1e86,
    1e87, 1e88, 1e89, 1e90, 1e91, 1e92, 1e93, 1e94, 1e95, 1e96, 1e97, 1e98, 1e99, 1e100, 1e101, 1e102,
    1e103, 1e104, 1e105, 1e106, 1e107, 1e108, 1e109, 1e110, 1e111, 1e112, 1e113, 1e114, 1e115, 1e116, 1e117,
    1e118, 1e119, 1e120, 1e121, 1e122, 1e123, 1e124, 1e125, 1e126, 1e127, 1e128, 1e129, 1e130, 1e131, 1e132,
    1e133, 1e134, 1e135, 1e136, 1e137, 1e138, 1e139, 1e140, 1e141, 1e142, 1e143, 1e144, 1e145, 1e146, 1e147,
    1e148, 1e149, 1e150, 1e151, 1e152, 1e153, 1e154, 1e155, 1e156, 1e157, 1e158, 1e159, 1e160, 1e161, 1e162,
    1e163, 1e164, 1e165, 1e166, 1e167, 1e168, 1e169, 1e170, 1e171, 1e172, 1e173, 1e174, 1e175, 1e176, 1e177,
    1e178, 1e179, 1e180, 1e181, 1e182, 1e183, 1e184, 1e185, 1e186, 1e187, 1e188, 1e189, 1e190, 1e191, 1e192,
    1e193, 1e194, 1e195, 1e196, 1e197, 1e198, 1e199, 1e200, 1e201, 1e202, 1e203, 1e204, 1e205, 1e206, 1e207,
    1e208, 1e209, 1e210, 1e211, 1e212, 1e213, 1e214, 1e215, 1e216, 1e217, 1e218, 1e219, 1e220, 1e221, 1e222,
    1e223, 1e224, 1e225, 1e226, 1e227, 1e228, 1e229, 1e230, 1e231, 1e232, 1e233, 1e234, 1e235, 1e236, 1e237,
    1e238, 1e239, 1e240, 1e241, 1e242, 1e243, 1e244, 1e245, 1e246, 1e247, 1e248, 1e249, 1e250, 1e251, 1e252,
    1e253, 1e254, 1e255, 1e256, 1e257, 1e258, 1e259, 1e260, 1e261, 1e262, 1e263, 1e264, 1e265, 1e266, 1e267,
    1e268, 1e269, 1e270, 1e271, 1e272, 1e273, 1e274, 1e275, 1e276, 1e277, 1e278, 1e279, 1e280, 1e281, 1e282,
    1e283, 1e284, 1e285, 1e286, 1e287, 1e288, 1e289, 1e290, 1e291, 1e292, 1e293, 1e294, 1e295, 1e296, 1e297,
    1e298, 1e299, 1e300,
};
#define POW10(i) (pow10_table[(i) + 300])

static const char digit_pairs[] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                                  "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                                  "8081828384858687888990919293949596979899";

/* Writes v with 10 significant digits in the shape of printf's %.10g (fixed for exponents -4..9,
 * scientific otherwise, trailing zeros dropped), several times faster than printf: a 2000 s run
 * logged every 10 ms writes three million numbers.  The last digit could differ from printf's
 * correctly rounded one (the value is within 1e-10 relative; tests/test_telemetry.c measures how
 * often: never, in 200000 random values), and is the same on every run. */
int tm_format_double(char *buf, double v)
{
    char *p = buf;
    if (v != v)
        return sprintf(buf, "nan");
    if (v < 0) {
        *p++ = '-';
        v = -v;
    }
    if (v == 0.0) {
        *p++ = '0';
        *p = '\0';
        return (int)(p - buf);
    }
    if (v > 1.7e308)
        return (int)(p - buf) + sprintf(p, "inf");
    /* decimal exponent from the binary one: floor((e2 - 1) log10 2), with 78913 / 2^18 ~ log10 2
     * (exact for |e2| < 1700); off by at most one, corrected below */
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    int e2 = (int)((bits >> 52) & 0x7ff) - 1022; /* v = f 2^e2 with f in [0.5, 1) (normal v) */
    int e = ((e2 - 1) * 78913) >> 18;
    if (e < -280 || e > 280) /* the scaling below would leave the table: rare, let printf do it */
        return (int)(p - buf) + sprintf(p, "%.10g", v);
    if (v >= POW10(e + 1))
        e++;
    else if (v < POW10(e))
        e--;
    unsigned long long m = (unsigned long long)(v * POW10(9 - e) + 0.5);
    if (m >= 10000000000ULL) { /* rounding carried into an 11th digit */
        m = (m + 5) / 10;
        e++;
    } else if (m < 1000000000ULL) {
        m = (unsigned long long)(v * POW10(10 - e) + 0.5);
        e--;
    }
    /* the 10 digits, then NULs: the layouts below copy blocks of a fixed size (no library call)
     * and move p by the part that counts; bytes past p are scratch within the caller's 24 */
    char digits[20] = {0};
    unsigned hi = (unsigned)(m / 100000), lo = (unsigned)(m % 100000);
    digits[4] = (char)('0' + hi % 10);
    memcpy(digits + 2, digit_pairs + 2 * ((hi / 10) % 100), 2);
    memcpy(digits + 0, digit_pairs + 2 * (hi / 1000), 2);
    digits[9] = (char)('0' + lo % 10);
    memcpy(digits + 7, digit_pairs + 2 * ((lo / 10) % 100), 2);
    memcpy(digits + 5, digit_pairs + 2 * (lo / 1000), 2);
    int nd = 10;
    while (nd > 1 && digits[nd - 1] == '0')
        nd--;
    if (e >= -4 && e < 10) {
        if (e < 0) {
            memcpy(p, "0.000", 5);
            p += 1 - e; /* "0." and -e - 1 zeros */
            memcpy(p, digits, 10);
            p += nd;
        } else {
            memcpy(p, digits, 10); /* the integer part, with its zeros when nd <= e */
            if (nd > e + 1) {
                p[e + 1] = '.';
                memcpy(p + e + 2, digits + e + 1, 9);
                p += nd + 1;
            } else {
                p += e + 1;
            }
        }
    } else {
        *p++ = digits[0];
        if (nd > 1) {
            *p++ = '.';
            memcpy(p, digits + 1, 9);
            p += nd - 1;
        }
        int ae = e < 0 ? -e : e;
        *p++ = 'e';
        *p++ = e < 0 ? '-' : '+';
        if (ae >= 100)
            *p++ = (char)('0' + ae / 100);
        memcpy(p, digit_pairs + 2 * (ae % 100), 2);
        p += 2;
    }
    *p = '\0';
    return (int)(p - buf);
}

/* The buffer's bytes go to the file.  When a write fails part way (ENOSPC, EFBIG past the file
 * size limit), the file is cut back to the last whole row it received and the log takes no more:
 * a reader never sees half a row.  The buffer only ever holds whole rows. */
static void log_write_out(TmLog *log)
{
    size_t off = 0;
    while (off < log->len && !log->error) {
        ssize_t n = write(log->fd, log->buf + off, log->len - off);
        if (n > 0)
            off += (size_t)n;
        else if (n < 0 && errno == EINTR)
            continue;
        else
            log->error = n < 0 ? errno : EIO;
    }
    if (log->error) {
        size_t whole = off;
        while (whole > 0 && log->buf[whole - 1] != '\n')
            whole--;
        if (whole < off)
            (void)!ftruncate(log->fd, (off_t)(log->bytes + (long long)whole)); /* a pipe cannot be cut */
        off = whole;
    }
    log->bytes += (long long)off;
    log->len = 0;
}

void tm_log_row(TmLog *log, const TmSample *s)
{
    if (!log->open || log->error)
        return;
    if (TM_LOG_BUF - log->len < TM_LOG_ROW_MAX)
        log_write_out(log);
    char *p = log->buf + log->len;
    for (int i = 0; i < TM_COUNT; i++) {
        /* most columns of most models are zero: spare them the formatter's call */
        if (s->v[i] == 0.0)
            *p++ = '0';
        else
            p += tm_format_double(p, s->v[i]);
        *p++ = ',';
    }
    p[-1] = '\n';
    log->len = (size_t)(p - log->buf);
    log->rows++;
}

int tm_log_flush(TmLog *log)
{
    if (!log->open)
        return 0;
    log_write_out(log);
    return log->error ? -1 : 0;
}

int tm_log_close(TmLog *log)
{
    if (!log->open)
        return 0;
    log_write_out(log);
    if (close(log->fd) != 0 && !log->error)
        log->error = errno;
    free(log->buf);
    log->buf = NULL;
    log->open = false;
    return log->error ? -1 : 0;
}
